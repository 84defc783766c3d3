#include "spatialpin/geometry/camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

TEST(PinholeCamera, FocalFromVerticalFovAndBack) {
  const double fov = 60.0 * M_PI / 180.0;
  const PinholeCamera c = PinholeCamera::FromVerticalFov(fov, 640, 480);
  EXPECT_NEAR(c.fy, 480.0 / (2.0 * std::tan(fov / 2.0)), 1e-9);
  EXPECT_NEAR(c.fx, c.fy, 1e-12);
  EXPECT_NEAR(c.VerticalFov(), fov, 1e-12);
  EXPECT_NEAR(c.cx, 319.5, 1e-12);
  EXPECT_NEAR(c.cy, 239.5, 1e-12);
}

TEST(PinholeCamera, ProjectBackProjectWithPerpendicularDepth) {
  const PinholeCamera c = PinholeCamera::FromVerticalFov(0.9, 320, 240);
  const Eigen::Vector2d uv(17.25, 201.5);
  const Eigen::Vector3d p = c.BackProject(uv, 1.7);
  EXPECT_DOUBLE_EQ(p.z(), 1.7);  // perpendicular depth, not ray length
  EXPECT_GT(p.norm(), 1.7);
  EXPECT_TRUE(c.Project(p).isApprox(uv, 1e-12));
  EXPECT_TRUE(c.Ray(uv).isApprox(p.normalized(), 1e-12));
}

TEST(PinholeCamera, OpenCvAxes) {
  const PinholeCamera c = PinholeCamera::FromVerticalFov(1.0, 100, 100);
  // x right, y down: a point right of and below the axis lands right and below the centre.
  const Eigen::Vector2d uv = c.Project({0.1, 0.1, 1.0});
  EXPECT_GT(uv.x(), c.cx);
  EXPECT_GT(uv.y(), c.cy);
}

TEST(PinholeCamera, ScaledKeepsRays) {
  const PinholeCamera c = PinholeCamera::FromVerticalFov(0.8, 640, 480);
  const PinholeCamera half = c.Scaled(0.5, 0.5);
  EXPECT_EQ(half.width, 320);
  // Pixel centre (i, j) of the half image covers full-image pixels 2i..2i+1.
  EXPECT_TRUE(half.Ray({10, 20}).isApprox(c.Ray({20.5, 40.5}), 1e-12));
}

TEST(PinholeCamera, CroppedShiftsThePrincipalPoint) {
  const PinholeCamera c = PinholeCamera::FromVerticalFov(0.8, 640, 480);
  const PinholeCamera crop = c.Cropped(100, 50, 64, 32);
  EXPECT_EQ(crop.width, 64);
  EXPECT_EQ(crop.height, 32);
  const Eigen::Vector3d p(0.1, -0.05, 1.2);
  EXPECT_TRUE((crop.Project(p) + Eigen::Vector2d(100, 50)).isApprox(c.Project(p), 1e-12));
}

TEST(PinholeCamera, ValidateNamesTheProblem) {
  PinholeCamera c = PinholeCamera::FromVerticalFov(0.8, 640, 480);
  EXPECT_NO_THROW(c.Validate("camera.json"));
  c.cx = 2000;
  try {
    c.Validate("camera.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera.json"), std::string::npos);
  }
  c = PinholeCamera::FromVerticalFov(0.8, 640, 480);
  c.fx = std::nan("");
  EXPECT_THROW(c.Validate("x"), Error);
}

}  // namespace
}  // namespace spatialpin

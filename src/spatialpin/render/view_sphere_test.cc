#include "spatialpin/render/view_sphere.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/icosphere.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

TEST(ViewSphere, CameraLooksAtTheCentreWithObjectUpUp) {
  const Eigen::Vector3d centre(0.1, -0.2, 0.3);
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.8, 0.2),
                                     Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.01, 0, -1)}) {
    const Rigid3 camera_from_object = CameraLookingAt(centre, dir, 2.0);
    const Eigen::Matrix3d r = camera_from_object.RotationMatrix();
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    // The centre sits on the optical axis at the distance; the camera at centre + 2 dir.
    EXPECT_TRUE((camera_from_object * centre).isApprox(Eigen::Vector3d(0, 0, 2.0), 1e-12));
    EXPECT_TRUE(camera_from_object.Inverse().translation.isApprox(centre + 2.0 * dir.normalized(), 1e-12));
    // Object +z (or +y looking along z) points up in the image: smaller camera y.
    const Eigen::Vector3d up = std::abs(dir.normalized().z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    EXPECT_LT((camera_from_object * (centre + 0.1 * up)).y(), -1e-3);
  }
  EXPECT_THROW(CameraLookingAt(centre, Eigen::Vector3d::Zero(), 1.0), Error);
  EXPECT_THROW(CameraLookingAt(centre, Eigen::Vector3d::UnitX(), 0.0), Error);
}

TEST(ViewSphere, FillingDistanceMakesTheSilhouetteSpanTheImage) {
  const PinholeCamera cam = PinholeCamera::FromVerticalFov(50.0 * M_PI / 180.0, 128, 96);
  const double r = 0.1, d = FillingDistance(r, cam);
  // Silhouette radius f tan(asin(r / d)) equals half the narrower side.
  EXPECT_NEAR(cam.fy * std::tan(std::asin(r / d)), 48.0, 1e-9);
  const Icosphere s = MakeIcosphere(4);
  TriangleMesh sphere;
  for (const auto& v : s.vertices) sphere.vertices.push_back((r * v).cast<float>());
  sphere.faces = s.faces;
  cv::Mat mask;
  RenderMask(sphere, Sim3(CameraLookingAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3), d)), cam, mask);
  const cv::Rect box = cv::boundingRect(mask);
  EXPECT_GE(box.height, 94);  // rows 1..94 at least: the circle touches top and bottom
  EXPECT_NEAR(box.width, 96, 2);
  EXPECT_THROW(FillingDistance(0.0, cam), Error);
}

}  // namespace
}  // namespace spatialpin

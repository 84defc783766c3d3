#include "spatialpin/mesh/depth_lift.h"

#include <gtest/gtest.h>

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Analytic depth of a sphere: the nearer ray intersection, as perpendicular depth.
void SphereDepth(const PinholeCamera& camera, const Eigen::Vector3d& c, double r, cv::Mat& mask, cv::Mat& depth) {
  mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  depth = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d d = camera.Ray({u, v});
      const double b = d.dot(c), disc = b * b - (c.squaredNorm() - r * r);
      if (disc < 0) continue;
      const double t = b - std::sqrt(disc);
      mask.at<uint8_t>(v, u) = 255;
      depth.at<float>(v, u) = static_cast<float>(t * d.z());
    }
}

TEST(DepthLift, BoxIsCompletedBySymmetry) {
  // A box seen over a corner: its silhouette rim is made of edges surrounding
  // its centre, so the central-symmetry completion recovers it.
  const PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 320, 240);
  const Primitive box = MakeBox(0.12, 0.08, 0.06);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const Sim3 camera_from_object(1.0, q, {0.03, 0.0, 0.6});
  RenderItem item;
  item.mesh = &box.mesh;
  item.camera_from_object = camera_from_object;
  RenderLayers layers;
  layers.depth = true;
  const RenderResult r = Render({item}, camera, layers);
  const TriangleMesh m = DepthLift(camera, r.mask, r.depth);
  EXPECT_GT(m.Volume(), 0.0);
  EXPECT_LT((m.Centroid() - camera_from_object.translation).norm(), 0.01);
  EXPECT_NEAR(m.Volume(), 0.12 * 0.08 * 0.06, 0.25 * 0.12 * 0.08 * 0.06);
}

TEST(DepthLift, SphereRimIsExtrapolatedToItsSilhouette) {
  // A smooth rim is seen in front of the true silhouette generator; the
  // sqrt-profile extrapolation of the rim depth brings the centre back to
  // within a few millimetres (without it, ~2 cm short for this 20 px sphere).
  const PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 320, 240);
  const Eigen::Vector3d c(0.05, -0.02, 0.6);
  const double r = 0.05;
  cv::Mat mask, depth;
  SphereDepth(camera, c, r, mask, depth);
  const TriangleMesh m = DepthLift(camera, mask, depth);
  ASSERT_FALSE(m.empty());
  EXPECT_GT(m.Volume(), 0.0);  // closed and outward
  const auto [lo, hi] = m.Bounds();
  const Eigen::Vector3d mid = (lo + hi) / 2;
  EXPECT_LT((mid - c).head<2>().norm(), 0.003);
  EXPECT_LT(std::abs(mid.z() - c.z()), 0.008);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(hi[a] - lo[a], 2 * r, 0.25 * r) << a;
}

TEST(DepthLift, TooFewPixelsIsAnError) {
  const PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 64, 48);
  cv::Mat mask = cv::Mat::zeros(48, 64, CV_8U), depth = cv::Mat::zeros(48, 64, CV_32F);
  mask(cv::Rect(10, 10, 3, 3)).setTo(255);
  depth(cv::Rect(10, 10, 3, 3)).setTo(1.0f);
  EXPECT_THROW(DepthLift(camera, mask, depth), Error);
  mask(cv::Rect(10, 10, 20, 20)).setTo(255);  // plenty of pixels, none with depth
  depth.setTo(0.0f);
  EXPECT_THROW(DepthLift(camera, mask, depth), Error);
}

}  // namespace
}  // namespace spatialpin

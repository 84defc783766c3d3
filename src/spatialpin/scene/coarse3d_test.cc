#include "spatialpin/scene/coarse3d.h"

#include <gtest/gtest.h>

#include "spatialpin/scene/test_scenes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Depth of a table plane seen by a camera `height` above it, pitched down.
cv::Mat TableDepth(const PinholeCamera& camera, double pitch_rad, double height) {
  const Eigen::Vector3d up(0, -std::cos(pitch_rad), -std::sin(pitch_rad));  // world up in camera coordinates
  cv::Mat depth = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = camera.BackProject({u, v}, 1.0);
      const double t = -height / ray.dot(up);  // ray · up < 0 below the horizon
      if (t > 0 && t < 5.0) depth.at<float>(v, u) = static_cast<float>(t);
    }
  return depth;
}

TEST(CoarseScene, SupportPlaneSetsAGravityFrame) {
  const PinholeCamera camera = testing::TestCamera();
  const double pitch = 40.0 * M_PI / 180.0;
  const cv::Mat depth = TableDepth(camera, pitch, 0.6);
  const CoarseScene cs = EstimateCoarseScene(depth, camera, cv::Mat());
  ASSERT_TRUE(cs.support_plane.has_value());
  EXPECT_EQ(cs.frame_source, "support-plane");
  const Eigen::Vector3d up_world = cs.world_from_camera.rotation * cs.support_plane->up_camera;
  EXPECT_TRUE(up_world.isApprox(Eigen::Vector3d::UnitZ(), 1e-6));
  EXPECT_NEAR(cs.support_plane->height_world, -0.6, 1e-3);
  // The table spans world z ≈ -0.6 only; it lies in front of the camera (y > 0).
  EXPECT_NEAR(cs.scene_min_m.z(), -0.6, 2e-3);
  EXPECT_NEAR(cs.scene_max_m.z(), -0.6, 2e-3);
  EXPECT_GT(cs.scene_min_m.y(), 0.0);
}

TEST(CoarseScene, ShotAngleOverridesThePlane) {
  const PinholeCamera camera = testing::TestCamera();
  const cv::Mat depth = TableDepth(camera, 0.5, 0.5);
  CoarseSceneOptions opt;
  opt.shot_angle = ShotAngle::kTopDown;
  const CoarseScene cs = EstimateCoarseScene(depth, camera, cv::Mat(), opt);
  EXPECT_EQ(cs.frame_source, "shot-angle:top-down");
  EXPECT_TRUE(cs.world_from_camera.Matrix().isApprox(WorldFromCameraForShotAngle(ShotAngle::kTopDown).Matrix()));
  EXPECT_TRUE(cs.support_plane.has_value());
}

// The gravity rule: a table seen from above keeps defining up whatever the
// VLM calls the shot; the VLM's angle decides only where the geometry cannot.
TEST(CoarseScene, AShotAngleCannotTiltTheTablesUp) {
  const PinholeCamera camera = testing::TestCamera();
  const cv::Mat depth = TableDepth(camera, 35.0 * M_PI / 180.0, 0.6);
  const CoarseScene plane = EstimateCoarseScene(depth, camera, cv::Mat());
  for (ShotAngle said : {ShotAngle::kHorizontal, ShotAngle::kTopDown, ShotAngle::kBottomUp}) {
    const CoarseScene cs = ApplyShotAngle(plane, said, depth, camera);
    EXPECT_EQ(cs.frame_source, "support-plane (shot angle: " + ToString(said) + ")");
    EXPECT_TRUE(cs.world_from_camera.Matrix().isApprox(plane.world_from_camera.Matrix()));
    EXPECT_NEAR(cs.support_plane->height_world, -0.6, 1e-3);
    EXPECT_TRUE(cs.scene_min_m.isApprox(plane.scene_min_m));
  }
}

TEST(CoarseScene, ShotAngleChoosesWhereThePlaneCannotTell) {
  const PinholeCamera camera = testing::TestCamera();
  // Straight down at a table: the plane faces the camera, not up in the image.
  const cv::Mat depth(camera.height, camera.width, CV_32F, cv::Scalar(0.8));
  const CoarseScene plane = EstimateCoarseScene(depth, camera, cv::Mat());
  ASSERT_TRUE(plane.support_plane.has_value());
  const CoarseScene top = ApplyShotAngle(plane, ShotAngle::kTopDown, depth, camera);
  EXPECT_EQ(top.frame_source, "support-plane (shot angle: top-down: the plane is the floor or table)");
  EXPECT_TRUE((top.world_from_camera.rotation * plane.support_plane->up_camera).isApprox(Eigen::Vector3d::UnitZ(), 1e-6));
  // Called horizontal, the same plane is a wall in front of a level camera.
  const CoarseScene wall = ApplyShotAngle(plane, ShotAngle::kHorizontal, depth, camera);
  EXPECT_EQ(wall.frame_source, "shot-angle:horizontal");
  EXPECT_TRUE(wall.world_from_camera.Matrix().isApprox(WorldFromCameraForShotAngle(ShotAngle::kHorizontal).Matrix()));
  EXPECT_NEAR(wall.scene_min_m.y(), 0.8, 1e-3);  // the wall 0.8 m ahead
}

TEST(CoarseScene, EmptyDepthIsAnError) {
  const PinholeCamera camera = testing::TestCamera();
  EXPECT_THROW(EstimateCoarseScene(cv::Mat::zeros(camera.height, camera.width, CV_32F), camera, cv::Mat()), Error);
}

}  // namespace
}  // namespace spatialpin

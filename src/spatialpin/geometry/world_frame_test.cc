#include "spatialpin/geometry/world_frame.h"

#include <gtest/gtest.h>

namespace spatialpin {
namespace {

void ExpectRightHanded(const Rigid3& world_from_camera) {
  const Eigen::Matrix3d r = world_from_camera.RotationMatrix();
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_TRUE((r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(WorldFrame, HorizontalIsXZMinusY) {
  const Rigid3 w = WorldFromCameraForShotAngle(ShotAngle::kHorizontal);
  ExpectRightHanded(w);
  const Eigen::Vector3d p_cam(0.1, 0.2, 0.3);
  EXPECT_TRUE((w * p_cam).isApprox(Eigen::Vector3d(0.1, 0.3, -0.2)));
  // Camera forward is world +y (away from the viewer), image up is world +z.
  EXPECT_TRUE((w * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((w * -Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(WorldFrame, TopDownDepthIsMinusZ) {
  const Rigid3 w = WorldFromCameraForShotAngle(ShotAngle::kTopDown);
  ExpectRightHanded(w);
  EXPECT_TRUE((w * Eigen::Vector3d(0, 0, 2)).isApprox(Eigen::Vector3d(0, 0, -2)));
  EXPECT_TRUE((w * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX()));
}

TEST(WorldFrame, BottomUpDepthIsPlusZ) {
  const Rigid3 w = WorldFromCameraForShotAngle(ShotAngle::kBottomUp);
  ExpectRightHanded(w);
  EXPECT_TRUE((w * Eigen::Vector3d(0, 0, 2)).isApprox(Eigen::Vector3d(0, 0, 2)));
  EXPECT_TRUE((w * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX()));
}

TEST(WorldFrame, GravityFrameFromUpVector) {
  // Camera pitched 30 degrees down: world up, seen from the camera, is image-up
  // tilted back toward the viewer (-z).
  const double pitch = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d up_camera(0, -std::cos(pitch), -std::sin(pitch));
  const Rigid3 w = WorldFromCameraForUp(up_camera);
  ExpectRightHanded(w);
  EXPECT_TRUE((w.rotation * up_camera).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // Camera forward projects on world +y, camera right stays world +x.
  const Eigen::Vector3d fwd = w.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(fwd.x(), 0, 1e-12);
  EXPECT_NEAR(fwd.y(), std::cos(pitch), 1e-12);
  EXPECT_NEAR(fwd.z(), -std::sin(pitch), 1e-12);  // looking down
  EXPECT_TRUE((w.rotation * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  // With a level camera it equals the horizontal shot-angle frame.
  EXPECT_TRUE(WorldFromCameraForUp({0, -1, 0}).Matrix().isApprox(
      WorldFromCameraForShotAngle(ShotAngle::kHorizontal).Matrix(), 1e-12));
}

TEST(WorldFrame, GravityFrameLookingStraightDown) {
  const Rigid3 w = WorldFromCameraForUp({0, 0, -1});
  ExpectRightHanded(w);
  EXPECT_TRUE(w.Matrix().isApprox(WorldFromCameraForShotAngle(ShotAngle::kTopDown).Matrix(), 1e-12));
}

TEST(WorldFrame, GravityFrameLookingStraightUp) {
  const Rigid3 w = WorldFromCameraForUp({0, 0, 1});
  ExpectRightHanded(w);
  EXPECT_TRUE(w.Matrix().isApprox(WorldFromCameraForShotAngle(ShotAngle::kBottomUp).Matrix(), 1e-12));
}

TEST(WorldFrame, ParsesShotAngles) {
  EXPECT_EQ(ParseShotAngle("Top-Down"), ShotAngle::kTopDown);
  EXPECT_EQ(ParseShotAngle("bottom_up"), ShotAngle::kBottomUp);
  EXPECT_EQ(ParseShotAngle(" horizontal."), ShotAngle::kHorizontal);
  EXPECT_FALSE(ParseShotAngle("oblique").has_value());
  EXPECT_EQ(ToString(ShotAngle::kTopDown), "top-down");
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/geometry/rigid3.h"

#include <gtest/gtest.h>

namespace spatialpin {
namespace {

Rigid3 SomeTransform(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())), t);
}

TEST(Rigid3, ComposesLeftToRight) {
  const Rigid3 world_from_camera = SomeTransform(0.3, {1, 2, 3}, {0.1, -0.2, 0.5});
  const Rigid3 camera_from_object = SomeTransform(-1.1, {0, 1, 0}, {0.0, 0.0, 1.0});
  const Rigid3 world_from_object = world_from_camera * camera_from_object;
  const Eigen::Vector3d p_object(0.05, 0.02, -0.03);
  EXPECT_TRUE((world_from_object * p_object).isApprox(world_from_camera * (camera_from_object * p_object), 1e-12));
}

TEST(Rigid3, InverseUndoes) {
  const Rigid3 b_from_a = SomeTransform(2.0, {0.3, -1, 0.2}, {1, 2, 3});
  const Eigen::Vector3d p(0.4, 0.5, 0.6);
  EXPECT_TRUE((b_from_a.Inverse() * (b_from_a * p)).isApprox(p, 1e-12));
  EXPECT_TRUE((b_from_a * b_from_a.Inverse()).Matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12));
}

TEST(Rigid3, MatrixRoundTrip) {
  const Rigid3 t = SomeTransform(0.7, {1, 1, 0}, {3, 2, 1});
  const Rigid3 back = Rigid3::FromMatrix(t.Matrix());
  EXPECT_TRUE(back.Matrix().isApprox(t.Matrix(), 1e-12));
}

TEST(Sim3, ScalesThenRotatesThenTranslates) {
  const Sim3 b_from_a(2.0, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())), {1, 0, 0});
  EXPECT_TRUE((b_from_a * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 2, 0), 1e-12));
  const Sim3 c_from_b(0.5, Eigen::Quaterniond::Identity(), {0, 0, 1});
  const Eigen::Vector3d p(0.3, 0.2, 0.1);
  EXPECT_TRUE(((c_from_b * b_from_a) * p).isApprox(c_from_b * (b_from_a * p), 1e-12));
  EXPECT_TRUE((b_from_a.Inverse() * (b_from_a * p)).isApprox(p, 1e-12));
  EXPECT_TRUE((b_from_a.Matrix().topRightCorner<3, 1>().isApprox(Eigen::Vector3d(1, 0, 0))));
}

}  // namespace
}  // namespace spatialpin

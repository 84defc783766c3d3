#include "spatialpin/plan/waypoints.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/plan/plan_test_scene.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/units.h"

namespace spatialpin {
namespace {

using testing::TestBox;

// An upright mover at the origin and a target 30 cm to its +x at the same height.
struct Pair {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  SceneObject target = TestBox(2, {0.1, 0.1, 0.1}, {0.3, 0, 0});
};

void ExpectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { EXPECT_TRUE(a.isApprox(b, 1e-9) || (a - b).norm() < 1e-9) << a.transpose() << " vs " << b.transpose(); }

TEST(Waypoints, RotateSelfIsRightHandedAboutTheLocalAxis) {
  // Turned 90° about world x first, local z is world -y; +90° about local z
  // then takes local x to local y = world +z.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d out = RotateSelf(R, 2, 90 * kDeg);
  ExpectNear(out.col(0), R.col(1));
  ExpectNear(out.col(2), R.col(2));  // the axis itself stays
  ExpectNear(RotateSelf(Eigen::Matrix3d::Identity(), 0, 90 * kDeg).col(1), Eigen::Vector3d::UnitZ());
}

TEST(Waypoints, RelativeAxesFollowThePaper) {
  Pair p;
  const RelativeAxes a = RelativeAxesOf(p.c, p.target);
  ExpectNear(a.direction, Eigen::Vector3d::UnitX());
  ExpectNear(a.pitch_axis, Eigen::Vector3d::UnitX().cross(Eigen::Vector3d::UnitZ()));  // d × u = -y
  ExpectNear(a.yaw_axis, a.direction.cross(a.pitch_axis));                             // d × p = -z
  ExpectNear(a.yaw_axis, -Eigen::Vector3d::UnitZ());
}

TEST(Waypoints, PositivePitchTipsTheTopTowardTheTarget) {
  Pair p;
  const Eigen::Matrix3d out = RotateWref(p.R, p.c, p.target, RelativeAxis::kPitch, FixedRotation::kNone, 30 * kDeg);
  ExpectNear(out.col(2), Eigen::Vector3d(std::sin(30 * kDeg), 0, std::cos(30 * kDeg)));
  const Eigen::Matrix3d back = RotateWref(p.R, p.c, p.target, RelativeAxis::kPitch, FixedRotation::kNone, -30 * kDeg);
  ExpectNear(back.col(2), Eigen::Vector3d(-std::sin(30 * kDeg), 0, std::cos(30 * kDeg)));
}

TEST(Waypoints, FixedPitchPoursTowardOrAwayFromTheTarget) {
  Pair p;
  p.target.world_from_object.translation = Eigen::Vector3d(0.3, 0, 0.1);  // above and to the side
  const Eigen::Vector3d d = Eigen::Vector3d(0.3, 0, 0.1).normalized();
  ExpectNear(RotateWref(p.R, p.c, p.target, RelativeAxis::kPitch, FixedRotation::kTowards, 0).col(2), d);
  ExpectNear(RotateWref(p.R, p.c, p.target, RelativeAxis::kPitch, FixedRotation::kBack, 0).col(2), -d);
}

TEST(Waypoints, YawTurnsTheFrontTowardTheTarget) {
  Pair p;  // front = -local y = world -y; the target is at +x
  const Eigen::Matrix3d out = RotateWref(p.R, p.c, p.target, RelativeAxis::kYaw, FixedRotation::kNone, 90 * kDeg);
  ExpectNear(-out.col(1), Eigen::Vector3d::UnitX());
  ExpectNear(out.col(2), Eigen::Vector3d::UnitZ());  // stays upright
  const Eigen::Matrix3d half = RotateWref(p.R, p.c, p.target, RelativeAxis::kYaw, FixedRotation::kNone, 45 * kDeg);
  EXPECT_GT(-half.col(1).dot(Eigen::Vector3d::UnitX()), 0.7);
  ExpectNear(-RotateWref(p.R, p.c, p.target, RelativeAxis::kYaw, FixedRotation::kTowards, 0).col(1),
             Eigen::Vector3d::UnitX());
  ExpectNear(-RotateWref(p.R, p.c, p.target, RelativeAxis::kYaw, FixedRotation::kBack, 0).col(1),
             -Eigen::Vector3d::UnitX());
  // With the target on the other side, the same +90° turns the other way.
  p.target.world_from_object.translation = Eigen::Vector3d(-0.3, 0, 0);
  ExpectNear(-RotateWref(p.R, p.c, p.target, RelativeAxis::kYaw, FixedRotation::kNone, 90 * kDeg).col(1),
             -Eigen::Vector3d::UnitX());
}

TEST(Waypoints, RollIsRightHandedAboutTheDirection) {
  Pair p;
  const Eigen::Matrix3d out = RotateWref(p.R, p.c, p.target, RelativeAxis::kRoll, FixedRotation::kNone, 90 * kDeg);
  ExpectNear(out.col(1), Eigen::Vector3d::UnitZ());  // about +x: y -> z
  ExpectNear(out.col(0), Eigen::Vector3d::UnitX());
}

TEST(Waypoints, TargetDirectlyAboveUsesItsYAxis) {
  Pair p;
  p.target.world_from_object.translation = Eigen::Vector3d(0, 0, 0.3);
  const RelativeAxes a = RelativeAxesOf(p.c, p.target);
  ASSERT_TRUE(a.pitch_axis.allFinite());
  ExpectNear(a.pitch_axis, Eigen::Vector3d::UnitZ().cross(Eigen::Vector3d::UnitY()));  // d × y_t = -x
  const Eigen::Matrix3d out = RotateWref(p.R, p.c, p.target, RelativeAxis::kPitch, FixedRotation::kNone, 90 * kDeg);
  EXPECT_NEAR(out.col(2).dot(Eigen::Vector3d::UnitZ()), 0, 1e-9);
  EXPECT_NEAR(out.determinant(), 1, 1e-9);
  // The top already points at the target: fixed_towards keeps it.
  EXPECT_TRUE(RotateWref(p.R, p.c, p.target, RelativeAxis::kPitch, FixedRotation::kTowards, 0).isApprox(p.R, 1e-9));
  p.target.world_from_object.translation = Eigen::Vector3d::Zero();
  EXPECT_THAT(testing::ErrorOf([&] { RelativeAxesOf(p.c, p.target); }), ::testing::HasSubstr("centre of target 2"));
}

TEST(Waypoints, TranslationsUseTheTargetsAxesAndTheReferenceLine) {
  Scene scene = testing::TabletopScene();
  // Target 3 turned 90° about z: its local x is world +y.
  scene.objects[2].world_from_object.rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  MotionPlan plan = ParseMotionPlanText(
      "translate_tar_obj(1, 3, [10, 0, 5])\n"
      "translate_direc_axis(1, 1, 2, 10)\n"
      "translate_direc_axis(1, 2, 1, 4)\n"
      "rotate_self(1, z, 90)\n",
      "p");
  ValidateMotionPlan(plan, scene, 1, "p");
  const auto w = PlanWaypoints(plan, scene);
  ASSERT_EQ(w.size(), 5u);
  ExpectNear(w[0].world_from_object.translation, Eigen::Vector3d(0, 0, 0.03));
  const Eigen::Vector3d c1(0.3, 0.1, 0.09);
  ExpectNear(w[1].world_from_object.translation, c1);
  const Eigen::Vector3d e = (Eigen::Vector3d(0, 0.2, 0.1) - c1).normalized();
  const Eigen::Vector3d c2 = c1 + 0.1 * e;
  ExpectNear(w[2].world_from_object.translation, c2);
  // The object as reference 2: positive still brings the two closer.
  const Eigen::Vector3d c3 = c2 + 0.04 * (Eigen::Vector3d(0, 0.2, 0.1) - c2).normalized();
  ExpectNear(w[3].world_from_object.translation, c3);
  ExpectNear(w[4].world_from_object.translation, c3);
  ExpectNear(w[4].world_from_object.RotationMatrix().col(0), Eigen::Vector3d::UnitY());
  EXPECT_TRUE(w[3].world_from_object.rotation.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(Waypoints, ResampleRulesFollowThePaper) {
  const Scene scene = testing::TabletopScene();
  const auto rule = [&](const std::string& step) {
    MotionPlan plan = ParseMotionPlanText(step, "p");
    ValidateMotionPlan(plan, scene, 1, "p");
    return PlanWaypoints(plan, scene).back().resample;
  };
  using B = std::array<bool, 3>;
  using S = std::array<int, 3>;
  EXPECT_EQ(rule("translate_tar_obj(1, 3, [0, 0, 0])").sampled, (B{true, true, true}));
  EXPECT_EQ(rule("translate_tar_obj(1, 3, [0, 0, 0])").sign, (S{0, 0, 0}));
  EXPECT_EQ(rule("translate_tar_obj(1, 3, [0, 0, 8])").sampled, (B{false, false, true}));
  EXPECT_EQ(rule("translate_tar_obj(1, 3, [0, 0, -8])").sign, (S{0, 0, -1}));
  EXPECT_EQ(rule("translate_tar_obj(1, 3, [5, 2, 0])").sampled, (B{true, true, false}));
  EXPECT_EQ(rule("translate_tar_obj(1, 3, [5, 0, 3])").sampled, (B{true, true, true}));
  EXPECT_EQ(rule("translate_tar_obj(1, 3, [5, 0, 3])").sign, (S{0, 0, 1}));
  const ResampleRule along = rule("translate_direc_axis(1, 1, 3, -6)");
  EXPECT_EQ(along.sampled, (B{true, false, false}));
  EXPECT_EQ(along.sign, (S{-1, 0, 0}));
  ExpectNear(along.axes.col(0), (Eigen::Vector3d(0.3, 0, 0.04) - Eigen::Vector3d(0, 0, 0.03)).normalized());
}

}  // namespace
}  // namespace spatialpin

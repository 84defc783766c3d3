// Hostile plans for the planner (issue 16): a goal 1,000 km away once spun
// forever in ShapeCollision::MotionFree; now it is refused at once.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/plan/plan_test_scene.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;

std::vector<SemanticWaypoint> Waypoints(const Scene& scene, const std::string& text) {
  MotionPlan plan = ParseMotionPlanText(text, "p");
  ValidateMotionPlan(plan, scene, 1, "p");
  return PlanWaypoints(plan, scene);
}

TEST(TrajectoryHostile, AGoalFarOutsideTheSceneIsRefused) {
  const Scene scene = testing::TabletopScene();
  // 1,000 km along x.
  const auto w = Waypoints(scene, "translate_tar_obj(1, 2, [100000000, 0, 0])\n");
  EXPECT_THAT(ErrorOf([&] { PlanTrajectory(scene, 1, w, {}); }),
              HasSubstr("plan: step 1 (translate_tar_obj): the goal (1e+06, "));
  EXPECT_THAT(ErrorOf([&] { PlanTrajectory(scene, 1, w, {}); }), HasSubstr("more than 2 m outside the scene's bounds"));
  // Just inside the margin is planned as before.
  EXPECT_NO_THROW(PlanTrajectory(scene, 1, Waypoints(scene, "translate_tar_obj(1, 3, [30, 0, 5])\n"), {}));
}

TEST(TrajectoryHostile, PlanningStopsOnceItsTimeBudgetIsSpent) {
  const Scene scene = testing::TabletopScene();
  const auto w = Waypoints(scene, "translate_tar_obj(1, 2, [0, 10, -7])\nrotate_self(1, z, 90)\n");
  TrajectoryOptions o;
  o.time_budget_s = 0;  // spent before the first segment starts
  EXPECT_THAT(ErrorOf([&] { PlanTrajectory(scene, 1, w, o); }),
              HasSubstr("plan: step 1 (translate_tar_obj): the planning time budget of 0 s is spent"));
}

}  // namespace
}  // namespace spatialpin

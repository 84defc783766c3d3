#include "spatialpin/plan/stack_task.h"

namespace spatialpin {

StackedTask StackTask(const Scene& scene, int pick, int onto, StackOptions options,
                      const TrajectoryOptions& trajectory_options, const GraspReply* reasoned) {
  if (reasoned) {
    options.drop_height_m = reasoned->drop_height_m;
    options.grasp_height_fraction = reasoned->grasp_height_fraction;
  }
  StackedTask t;
  t.plan = PlanStack(scene, pick, onto, options);
  t.trajectory = PlanTrajectory(scene, pick, t.plan.object_waypoints, trajectory_options);
  t.plan.placed = t.trajectory.waypoints.back().resolved;
  t.plan.placed.translation.z() -= options.drop_height_m;
  const SceneObject& object = *scene.Find(pick);
  const SceneObject& target = *scene.Find(onto);
  t.check = CheckStack(t.plan.placed, object.size_m, target.world_from_object, target.size_m);
  t.json = StackToJson(t.plan, t.check, EndEffectorTrajectory(t.plan, t.trajectory, trajectory_options.speed_m_s),
                       reasoned);
  return t;
}

}  // namespace spatialpin

#include "spatialpin/plan/plan_task.h"

namespace spatialpin {

PlannedTask PlanTask(MotionPlan plan, const Scene& scene, int object, const std::string& what,
                     const TrajectoryOptions& options) {
  PlannedTask task;
  ValidateMotionPlan(plan, scene, object, what);
  task.waypoints = PlanWaypoints(plan, scene);
  try {
    task.trajectory = PlanTrajectory(scene, plan.manipulating_object, task.waypoints, options);
  } catch (const Error& e) {
    throw NoPathError(e.what());
  }
  task.plan = std::move(plan);
  return task;
}

}  // namespace spatialpin

#pragma once

#include <string>
#include <vector>

#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/scene/scene.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

// A valid plan for which no collision-free trajectory was found (the
// server's 422), as opposed to a plan that does not fit the scene.
class NoPathError : public Error {
 public:
  using Error::Error;
};

struct PlannedTask {
  MotionPlan plan;  // validated: its object and targets exist in the scene
  std::vector<SemanticWaypoint> waypoints;
  Trajectory trajectory;
};

// The one way from a motion plan to a trajectory, for every command, the
// server, run and task discovery: validates `plan` against the scene
// (`object` >= 0 replaces the plan's manipulating object; errors name
// `what`), turns it into axes-constrained waypoints, then plans the
// collision-free smooth trajectory (NoPathError when there is none).
PlannedTask PlanTask(MotionPlan plan, const Scene& scene, int object, const std::string& what,
                     const TrajectoryOptions& options = {});

}  // namespace spatialpin

#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/plan/pick_stack.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/reason/task_replies.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

struct StackedTask {
  StackPlan plan;         // plan.placed: where the picked object comes to rest
  Trajectory trajectory;  // the picked object, carried
  StackCheck check;
  nlohmann::json json;    // stack.json (StackToJson)
};

// The one way to pick and stack, for the command and the Python module:
// the stack plan, the carried object's trajectory, the drop and the check.
// With `reasoned` (the VLM's grasp reply) its heights replace `options`'.
StackedTask StackTask(const Scene& scene, int pick, int onto, StackOptions options,
                      const TrajectoryOptions& trajectory_options, const GraspReply* reasoned = nullptr);

}  // namespace spatialpin

#pragma once

#include <filesystem>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/plan/plan_outputs.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/reason/vlm_pipeline.h"

namespace spatialpin {

// Discovering and planning robot tasks from one image (paper, appendix
// "Task Proposal" and "Axes-Constrained Motion Planning through Waypoint"):
// for each manipulating object the VLM proposes tasks; for each task it
// writes a motion plan, which is parsed, validated and planned into a
// trajectory. Each task gets `out_dir`/tasks/<nn>_<name>/ with
// motion_reply.txt, plan.json, trajectory.json, animation.glb and the video.
// An object whose proposal fails, or a task whose plan does not parse,
// validate or plan, is recorded with its reason and the others go on.
struct TaskDiscoveryOptions {
  std::vector<int> objects;  // manipulating objects; empty = every ok object
  TrajectoryOptions trajectory;
  bool video = true;
};

// Returns tasks.json's content (schema "spatialpin-tasks/1"): "objects"
// [{id, tasks | error, skipped}], "tasks" [{name, manipulating_object,
// interacting_object, description, folder, status: planned|failed, error |
// steps, path_length_m, duration_s, planning_ms, video}], "planned".
// `vlm` must have run its context stage. `on_task` (may be empty) sees each
// task's record as it finishes.
nlohmann::json DiscoverAndPlanTasks(const VlmPipeline& vlm, const SceneFolder& folder,
                                    const std::filesystem::path& out_dir, const TaskDiscoveryOptions& options,
                                    const std::function<void(const nlohmann::json&)>& on_task = {});

}  // namespace spatialpin

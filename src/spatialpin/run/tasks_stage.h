#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spatialpin/run/run_progress.h"
#include "spatialpin/plan/task_discovery.h"
#include "spatialpin/reason/vlm_pipeline.h"

namespace spatialpin {

// `spatialpin run --tasks`: DiscoverAndPlanTasks on the loaded scene folder
// with `vlm` (its context stage run on that scene), writing
// tasks.json and tasks/<nn>_<name>/ into `out_dir`. Returns the names
// written, relative to `out_dir`. Tasks that fail keep their reasons in
// tasks.json (the report shows them); the run goes on.
std::vector<std::string> WriteTasksStage(const SceneFolder& folder, const VlmPipeline& vlm,
                                         const TaskDiscoveryOptions& options, const std::filesystem::path& out_dir,
                                         RunProgress* progress);

}  // namespace spatialpin

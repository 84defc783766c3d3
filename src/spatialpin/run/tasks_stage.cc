#include "spatialpin/run/tasks_stage.h"

#include <fmt/format.h>

#include "spatialpin/util/json_file.h"

namespace spatialpin {

namespace fs = std::filesystem;

std::vector<std::string> WriteTasksStage(const SceneFolder& folder, const VlmPipeline& vlm,
                                         const TaskDiscoveryOptions& options, const fs::path& out_dir,
                                         RunProgress* progress) {
  const nlohmann::json summary = DiscoverAndPlanTasks(vlm, folder, out_dir, options, [progress](const nlohmann::json& t) {
    if (progress)
      progress->Detail(fmt::format("task {} ({}): {}", t["folder"].get<std::string>(), t["name"].get<std::string>(),
                                   t["status"].get<std::string>()));
  });
  WriteJsonFileAtomic(out_dir / "tasks.json", summary);
  std::vector<std::string> written{"tasks.json"};
  if (fs::is_directory(out_dir / "tasks"))
    for (const auto& e : fs::recursive_directory_iterator(out_dir / "tasks"))
      if (e.is_regular_file()) written.push_back(e.path().lexically_relative(out_dir).generic_string());
  return written;
}

}  // namespace spatialpin

// `spatialpin tasks`: discover robot tasks in one image and plan each one
// (paper, "Discovering and Planning for Robotics Tasks from a Single Image").

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/pipeline/planning_scene.h"
#include "spatialpin/plan/task_discovery.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

namespace fs = std::filesystem;

void RegisterTasksCommand(CLI::App& app) {
  struct Args {
    std::string input, out;
    std::vector<int> objects;
    bool force = false, no_video = false;
    SceneFlags flags;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "tasks",
      "Let the VLM propose robot tasks for the objects of a scene and plan each one: tasks.json, and per "
      "task its motion plan, trajectory.json, animation.glb and video (needs a VLM or --vlm-replay)");
  cmd->add_option("input", a->input, "Scene folder (from `spatialpin scene`) or frame folder (reconstructed first)")
      ->required();
  cmd->add_option("-o,--out", a->out, "Output folder")->required();
  cmd->add_option("--object", a->objects, "Manipulating object id; repeat for several (default: every object)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_flag("--no-video", a->no_video, "Skip the rendered videos");
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  AddSceneFlags(cmd, &a->flags);
  cmd->callback([a, cmd] {
    a->flags.vlm = true;
    const ScenePipeline pipeline(ToPipelineOptions(a->flags, *cmd));
    PrepareOutputDir(a->out, "tasks.json", a->force, a->input);
    const fs::path out(a->out);
    const PlanningScene planning = LoadPlanningScene(pipeline, a->input, out);
    TaskDiscoveryOptions options;
    options.objects = a->objects;
    options.trajectory.seed = a->flags.opt.seed;  // --seed also seeds the obstacle clusters, resampling and RRT*
    options.video = !a->no_video;
    const nlohmann::json summary =
        DiscoverAndPlanTasks(*planning.conversation, planning.folder, out, options, [](const nlohmann::json& t) {
          const std::string head = fmt::format("task {}: object {} -> {}, {}", t["folder"].get<std::string>(),
                                               t["manipulating_object"].get<int>(), t["interacting_object"].get<int>(),
                                               t["name"].get<std::string>());
          if (t["status"] == "planned")
            std::printf("%s: %zu steps, path %.1f cm, %.2f s, planned in %.0f ms\n", head.c_str(),
                        t["steps"].get<size_t>(), 100 * t["path_length_m"].get<double>(), t["duration_s"].get<double>(),
                        t["planning_ms"].get<double>());
          else
            std::printf("%s: failed: %s\n", head.c_str(), t["error"].get<std::string>().c_str());
        });
    for (const nlohmann::json& o : summary["objects"]) {
      if (o.contains("error"))
        std::printf("object %d: no tasks: %s\n", o["id"].get<int>(), o["error"].get<std::string>().c_str());
      for (const auto& skipped : o.value("skipped", nlohmann::json::array()))
        std::fprintf(stderr, "tasks: object %d: skipped %s\n", o["id"].get<int>(), skipped.get<std::string>().c_str());
    }
    WriteJsonFileAtomic(out / "tasks.json", summary);
    const int planned = summary["planned"];
    const size_t total = summary["tasks"].size();
    std::printf("wrote %s/tasks.json: %d of %zu tasks planned\n", a->out.c_str(), planned, total);
    if (planned == 0)
      throw Error(fmt::format("tasks: no task could be planned for {} object(s); the reasons are in {}",
                              summary["objects"].size(), (out / "tasks.json").string()));
  });
}

}  // namespace spatialpin::cli

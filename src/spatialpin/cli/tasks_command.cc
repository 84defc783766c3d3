// `spatialpin tasks`: discover robot tasks in one image and plan each one
// (paper, "Discovering and Planning for Robotics Tasks from a Single Image"):
// the VLM proposes tasks per manipulating object, writes each task's
// axes-constrained motion plan, and every plan becomes a trajectory.

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/commands.h"
#include "spatialpin/cli/output_dir.h"
#include "spatialpin/cli/planning_scene.h"
#include "spatialpin/image/file_bytes.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/plan_outputs.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/scene/json_read.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {
namespace {

namespace fs = std::filesystem;

// "Can to Bowl Transfer" -> "can-to-bowl-transfer" (at most 40 characters).
std::string FolderName(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c)) out += static_cast<char>(std::tolower(c));
    else if (!out.empty() && out.back() != '-') out += '-';
    if (out.size() >= 40) break;
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "task" : out;
}

// Plans one proposed task into `dir`; returns its record for tasks.json.
nlohmann::json PlanTask(const VlmPipeline& vlm, const SceneFolder& folder, const ProposedTask& task, const fs::path& dir,
                        const TrajectoryOptions& options, bool video) {
  nlohmann::json record = {{"name", task.name},
                           {"manipulating_object", task.manipulating},
                           {"interacting_object", task.interacting},
                           {"description", task.description},
                           {"folder", dir.filename().string()}};
  try {
    fs::create_directories(dir);
    const std::string reply = vlm.PlanMotion(folder.scene, task);
    WriteFileAtomic(dir / "motion_reply.txt", reply);
    const std::string what = fmt::format("task '{}' motion plan ({})", task.name, (dir / "motion_reply.txt").string());
    MotionPlan plan = ParseMotionPlanText(reply, what);
    if (plan.task_name.empty()) plan.task_name = task.name;
    ValidateMotionPlan(plan, folder.scene, task.manipulating, what);
    WriteJsonFileAtomic(dir / "plan.json", MotionPlanToJson(plan));
    const Trajectory trajectory =
        PlanTrajectory(folder.scene, plan.manipulating_object, PlanWaypoints(plan, folder.scene), options);
    const fs::path video_path = WriteTrajectoryOutputs(folder, trajectory, dir, video);
    double length = 0;
    for (const TrajectorySegment& s : trajectory.segments) length += s.length_m;
    record["status"] = "planned";
    record["steps"] = plan.steps.size();
    record["path_length_m"] = length;
    record["duration_s"] = trajectory.duration_s;
    record["planning_ms"] = trajectory.planning_ms;
    if (!video_path.empty()) record["video"] = video_path.filename().string();
  } catch (const Error& e) {
    record["status"] = "failed";
    record["error"] = e.what();
  }
  return record;
}

}  // namespace

void RegisterTasksCommand(CLI::App& app) {
  struct Args {
    std::string input, out;
    std::vector<int> objects;
    bool force = false, no_video = false;
    SceneFlags flags;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "tasks", "Let the VLM propose robot tasks for the objects of a scene and plan each one: tasks.json, and per "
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
    const ScenePipeline pipeline(a->flags, *cmd);
    PrepareOutputDir(a->out, "tasks.json", a->force, a->input);
    const fs::path out(a->out);
    const PlanningScene planning = LoadPlanningScene(pipeline, a->input, out);
    const SceneFolder& folder = planning.folder;
    const VlmPipeline& vlm = *planning.result.conversation;

    std::vector<int> objects = a->objects;
    if (objects.empty())
      for (const SceneObject& o : folder.scene.objects)
        if (o.ok) objects.push_back(o.id);
    TrajectoryOptions options;
    options.seed = a->flags.opt.seed;  // --seed also seeds the obstacle clusters, resampling and RRT*

    nlohmann::json summary = {{"schema", "spatialpin-tasks/1"},
                              {"scene", folder.dir.string()},
                              {"objects", nlohmann::json::array()},
                              {"tasks", nlohmann::json::array()}};
    int planned = 0, index = 0;
    for (int id : objects) {
      nlohmann::json object = {{"id", id}};
      try {
        const TasksReply proposed = vlm.ProposeTasks(folder.scene, id);
        object["tasks"] = proposed.tasks.size();
        if (!proposed.skipped.empty()) object["skipped"] = proposed.skipped;
        for (const std::string& s : proposed.skipped) std::fprintf(stderr, "tasks: object %d: skipped %s\n", id, s.c_str());
        for (const ProposedTask& task : proposed.tasks) {
          const fs::path dir = out / "tasks" / fmt::format("{:02d}_{}", index++, FolderName(task.name));
          nlohmann::json record = PlanTask(vlm, folder, task, dir, options, !a->no_video);
          const bool ok = record["status"] == "planned";
          planned += ok;
          if (ok) {
            std::printf("task %s: object %d -> %d, %s: %zu steps, path %.1f cm, %.2f s, planned in %.0f ms\n",
                        dir.filename().c_str(), task.manipulating, task.interacting, task.name.c_str(),
                        record["steps"].get<size_t>(), 100 * record["path_length_m"].get<double>(),
                        record["duration_s"].get<double>(), record["planning_ms"].get<double>());
          } else {
            std::printf("task %s: object %d -> %d, %s: failed: %s\n", dir.filename().c_str(), task.manipulating,
                        task.interacting, task.name.c_str(), record["error"].get<std::string>().c_str());
          }
          summary["tasks"].push_back(std::move(record));
        }
      } catch (const Error& e) {
        object["error"] = e.what();
        std::printf("object %d: no tasks: %s\n", id, e.what());
      }
      summary["objects"].push_back(std::move(object));
    }
    summary["planned"] = planned;
    WriteJsonFileAtomic(out / "tasks.json", summary);
    const size_t total = summary["tasks"].size();
    std::printf("wrote %s/tasks.json: %d of %zu tasks planned\n", a->out.c_str(), planned, total);
    if (planned == 0)
      throw Error(fmt::format("tasks: no task could be planned for {} object(s); the reasons are in {}", objects.size(),
                              (out / "tasks.json").string()));
  });
}

}  // namespace spatialpin::cli

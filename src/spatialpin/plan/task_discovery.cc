#include "spatialpin/plan/plan_task.h"
#include "spatialpin/plan/task_discovery.h"

#include <cctype>
#include <string>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;

// "Can to Bowl Transfer" -> "can-to-bowl-transfer" (at most 40 characters).
std::string FolderName(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c))
      out += static_cast<char>(std::tolower(c));
    else if (!out.empty() && out.back() != '-')
      out += '-';
    if (out.size() >= 40) break;
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "task" : out;
}

// Plans one proposed task into `dir`; returns its record for tasks.json.
nlohmann::json PlanTask(const VlmPipeline& vlm, const SceneFolder& folder, const ProposedTask& task,
                        const fs::path& dir, const TrajectoryOptions& options, bool video) {
  nlohmann::json record = {{"name", task.name},
                           {"manipulating_object", task.manipulating},
                           {"interacting_object", task.interacting},
                           {"description", task.description},
                           {"folder", dir.filename().string()}};
  try {
    fs::create_directories(dir);
    const std::string what = fmt::format("task '{}' motion plan ({})", task.name, (dir / "motion_reply.txt").string());
    // A plan that does not parse or does not fit the scene is asked again with the complaint;
    // motion_reply.txt holds the last reply. Such a plan keeps no plan.json; one without a path does.
    MotionPlan parsed;
    vlm.PlanMotion(folder.scene, task, [&](const std::string& text) {
      WriteFileAtomic(dir / "motion_reply.txt", text);
      parsed = ParseMotionPlanText(text, what);
      ValidateMotionPlan(parsed, folder.scene, task.manipulating, what);
    });
    if (parsed.task_name.empty()) parsed.task_name = task.name;
    WriteJsonFileAtomic(dir / "plan.json", MotionPlanToJson(parsed));
    const PlannedTask planned = PlanTask(parsed, folder.scene, task.manipulating, what, options);
    const MotionPlan& plan = planned.plan;
    const Trajectory& trajectory = planned.trajectory;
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

nlohmann::json DiscoverAndPlanTasks(const VlmPipeline& vlm, const SceneFolder& folder, const fs::path& out_dir,
                                    const TaskDiscoveryOptions& options,
                                    const std::function<void(const nlohmann::json&)>& on_task) {
  std::vector<int> objects = options.objects;
  if (objects.empty())
    for (const SceneObject& o : folder.scene.objects)
      if (o.ok) objects.push_back(o.id);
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
      for (const ProposedTask& task : proposed.tasks) {
        const fs::path dir = out_dir / "tasks" / fmt::format("{:02d}_{}", index++, FolderName(task.name));
        nlohmann::json record = PlanTask(vlm, folder, task, dir, options.trajectory, options.video);
        planned += record["status"] == "planned";
        if (on_task) on_task(record);
        summary["tasks"].push_back(std::move(record));
      }
    } catch (const Error& e) {
      object["error"] = e.what();
    }
    summary["objects"].push_back(std::move(object));
  }
  summary["planned"] = planned;
  return summary;
}

}  // namespace spatialpin

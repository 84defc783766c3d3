#include "spatialpin/run/run_stages.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/plan/plan_task.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/plan_outputs.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace fs = std::filesystem;

std::vector<std::string> WriteContextStage(const fs::path& scene_dir, const fs::path& out_dir) {
  const SceneFolder folder = LoadSceneFolder(scene_dir);
  WriteContextFiles(folder.scene, folder.rgb, out_dir);
  std::vector<std::string> written{"context.txt"};
  if (!folder.rgb.empty()) written.push_back("axes.png");
  return written;
}

std::vector<std::string> WriteAnswersStage(const Scene& scene, const std::vector<std::string>& questions,
                                           const VlmAsk& vlm, const fs::path& out_dir, RunProgress* progress) {
  nlohmann::json answers = nlohmann::json::array();
  for (size_t i = 0; i < questions.size(); ++i) {
    const std::string& q = questions[i];
    if (progress) progress->Detail(fmt::format("question {}/{}", i + 1, questions.size()));
    nlohmann::json record{{"question", q}};
    try {
      record["geometric"] = AnswerToJson(q, AnswerGeometric(scene, q));
    } catch (const Error& e) {
      record["geometric"] = {{"error", e.what()}};
    }
    if (vlm) {
      try {
        const VlmAnswer a = vlm(q);
        record["vlm"] = {{"answer", a.answer}, {"reasoning", a.reasoning}};
      } catch (const Error& e) {
        record["vlm"] = {{"error", e.what()}};
      }
    }
    answers.push_back(std::move(record));
  }
  WriteJsonFileAtomic(out_dir / "answers.json", {{"schema", kRunAnswersSchema}, {"answers", answers}});
  return {"answers.json"};
}

std::vector<std::string> WritePlanStage(const fs::path& scene_dir, const PlanStageOptions& options,
                                        const fs::path& out_dir, RunProgress* progress) {
  const SceneFolder folder = LoadSceneFolder(scene_dir);
  TrajectoryOptions trajectory_options;
  trajectory_options.seed = options.seed;
  const PlannedTask task =
      PlanTask(ReadMotionPlan(options.plan_file), folder.scene, options.object, options.plan_file.string(),
               trajectory_options);
  const MotionPlan& plan = task.plan;
  const Trajectory& trajectory = task.trajectory;
  if (progress) progress->Detail(fmt::format("object {}: {} steps", plan.manipulating_object, plan.steps.size()));
  WriteJsonFileAtomic(out_dir / "plan.json", MotionPlanToJson(plan));
  if (progress) progress->Detail("writing the animation and the video");
  const fs::path video = WriteTrajectoryOutputs(folder, trajectory, out_dir, options.video);
  std::vector<std::string> written{"plan.json", "trajectory.json", "animation.glb"};
  if (!video.empty()) written.push_back(video.lexically_relative(out_dir).generic_string());
  const size_t n = trajectory.samples.size();
  if (!folder.rgb.empty() && n > 0 && options.filmstrip_frames > 0) {
    fs::create_directories(out_dir / "frames");
    const int k_max = std::max(1, options.filmstrip_frames - 1);
    for (int k = 0; k <= k_max && k < static_cast<int>(n); ++k) {
      const size_t index = n == 1 ? 0 : (n - 1) * static_cast<size_t>(k) / static_cast<size_t>(k_max);
      const std::string name = fmt::format("frames/frame_{}.png", k);
      WriteRgb(out_dir / name, RenderTrajectoryFrame(folder.scene, folder.rgb, trajectory, index));
      written.push_back(name);
    }
  }
  return written;
}

}  // namespace spatialpin

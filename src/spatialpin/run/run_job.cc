#include "spatialpin/run/run_job.h"

#include <algorithm>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/plan/task_discovery.h"
#include "spatialpin/report/run_report.h"
#include "spatialpin/run/run_stages.h"
#include "spatialpin/run/tasks_stage.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/output_dir.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;

// Stage numbers are fixed, so folder names stay put when optional stages are left out.
enum StageNumber { kInput = 0, kScene = 1, kContext = 2, kAnswers = 3, kPlan = 4, kTasks = 5, kReport = 6 };

std::string BackendText(const nlohmann::json& describe) {
  std::string s;
  for (const auto& [key, value] : describe.items())
    if (key != "seed") s += (s.empty() ? "" : " ") + key + "=" + (value.is_string() ? value.get<std::string>() : value.dump());
  return s;
}

bool Inside(const fs::path& path, const fs::path& folder) {
  const fs::path rel = fs::weakly_canonical(path).lexically_relative(fs::weakly_canonical(folder));
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::vector<StageOutcome> RunJob(const ScenePipeline& pipeline, const PipelineOptions& pipeline_options,
                                 const RunJobOptions& o, RunProgress* progress) {
  if (o.tasks && !pipeline.vlm()) throw Error("run: the tasks stage needs the pipeline's VLM (--vlm)");
  const RunInput& input = o.input;
  const std::vector<fs::path> input_files = RunInputFiles(input);
  if (!o.plan_file.empty() && !fs::is_regular_file(o.plan_file))
    throw Error(fmt::format("{}: no such plan file", o.plan_file.string()));
  const fs::path out = fs::absolute(o.out);
  if (fs::exists(out) && Inside(input.source, out))
    throw Error(fmt::format("{}: the input is inside the output folder {}; choose another -o", input.source.string(),
                            o.out.string()));
  // Copying a frame folder into itself never ends (it once filled the input with a 9.5 MB tree).
  if (fs::is_directory(input.source) && Inside(out, input.source))
    throw Error(fmt::format("{}: the output folder is inside the input frame folder {}; choose an -o outside it",
                            o.out.string(), input.source.string()));
  // report.html is rewritten by every run: one that no earlier report stage
  // listed in its manifest is the user's, --force or not (run.json alone
  // proves nothing: a run stopped before its report writes it too).
  if (fs::exists(out / "report.html")) {
    const auto manifest = ReadStageManifest(StageDir(out, kReport, "report"));
    const nlohmann::json outputs = manifest ? manifest->value("outputs", nlohmann::json::array()) : nlohmann::json::array();
    if (std::find(outputs.begin(), outputs.end(), "report.html") == outputs.end())
      throw Error(fmt::format("{}: exists and no earlier run's report stage wrote it; move it away or choose another -o",
                              (out / "report.html").string()));
  }
  PrepareOutputDir(out, "run.json", o.force, fs::is_directory(input.source) ? input.source : fs::path());

  const fs::path frame_dir = StageDir(out, kInput, "input") / "frame";
  const fs::path scene_dir = StageDir(out, kScene, "scene");
  std::vector<StageDef> stages;
  stages.push_back({kInput, "input", input_files, {{"source", input.source.string()}}, "frame folder",
                    [input](const StageContext& ctx) {
                      WriteRunInputFrame(input, ctx.dir / "frame");
                      return FilesUnder(ctx.dir);
                    }});
  std::vector<fs::path> scene_inputs{frame_dir};
  if (!pipeline_options.config.empty()) scene_inputs.push_back(fs::absolute(pipeline_options.config));
  stages.push_back({kScene, "scene", scene_inputs, SceneParameters(pipeline_options, pipeline),
                    BackendText(pipeline.Describe()), [&pipeline, frame_dir](const StageContext& ctx) {
                      SceneResult result = pipeline.Reconstruct(frame_dir, [&ctx](const std::string& what) {
                        if (ctx.progress) ctx.progress->Detail(what);
                      });
                      WriteSceneResult(result, ctx.dir, /*context_files=*/false);
                      return FilesUnder(ctx.dir);
                    }});
  stages.push_back({kContext, "context", {scene_dir}, nlohmann::json::object(), "spatial-context text",
                    [scene_dir](const StageContext& ctx) { return WriteContextStage(scene_dir, ctx.dir); }});
  if (!o.questions.empty()) {
    const std::string vlm = pipeline.vlm() ? pipeline.vlm()->Name() : "";
    stages.push_back({kAnswers, "answers", {scene_dir}, {{"questions", o.questions}, {"vlm", vlm}},
                      vlm.empty() ? "geometric" : "geometric, vlm " + vlm,
                      [&o, &pipeline, scene_dir](const StageContext& ctx) {
                        const SceneFolder folder = LoadSceneFolder(scene_dir);
                        VlmAsk ask;
                        if (pipeline.vlm()) {
                          // The scene stage's conversation goes on: objects, canonicalization, context.
                          std::shared_ptr<VlmPipeline> conversation =
                              pipeline.ResumeConversation(scene_dir, folder.scene, folder.rgb);
                          ask = [conversation](const std::string& q) { return conversation->Ask(q); };
                        }
                        return WriteAnswersStage(folder.scene, o.questions, ask, ctx.dir, ctx.progress);
                      }});
  }
  if (!o.plan_file.empty()) {
    PlanStageOptions plan{fs::absolute(o.plan_file), o.object, o.plan_seed, o.video};
    stages.push_back({kPlan, "plan", {scene_dir, plan.plan_file},
                      {{"object", o.object}, {"seed", o.plan_seed}, {"video", o.video}},
                      "waypoints, RRT* (OMPL), spline smoothing", [plan, scene_dir](const StageContext& ctx) {
                        return WritePlanStage(scene_dir, plan, ctx.dir, ctx.progress);
                      }});
  }
  if (o.tasks) {
    TaskDiscoveryOptions options;
    options.trajectory.seed = o.plan_seed;
    options.video = o.video;
    stages.push_back({kTasks, "tasks", {scene_dir}, {{"seed", o.plan_seed}, {"video", o.video}},
                      "vlm " + pipeline.vlm()->Name() + "; waypoints, RRT* (OMPL), spline smoothing",
                      [&pipeline, options, scene_dir](const StageContext& ctx) {
                        const SceneFolder folder = LoadSceneFolder(scene_dir);
                        const auto conversation = pipeline.ResumeConversation(scene_dir, folder.scene, folder.rgb);
                        return WriteTasksStage(folder, *conversation, options, ctx.dir, ctx.progress);
                      }});
  }
  std::vector<fs::path> report_inputs;
  std::vector<ReportStage> report_stages;
  for (const StageDef& s : stages) {
    report_inputs.push_back(StageDir(out, s.number, s.name));
    report_stages.push_back({s.name, StageDir(out, s.number, s.name)});
  }
  report_stages.push_back({"report", StageDir(out, kReport, "report")});
  stages.push_back({kReport, "report", report_inputs, nlohmann::json::object(), "html",
                    [out, report_stages](const StageContext&) {
                      WriteRunReport(out, report_stages);
                      return std::vector<std::string>{"../report.html"};
                    }});

  nlohmann::json run{{"schema", "spatialpin-run/1"}, {"input", input.source.string()}, {"stages", nlohmann::json::array()}};
  for (const StageDef& s : stages) run["stages"].push_back(StageDir(out, s.number, s.name).filename().string());
  WriteJsonFileAtomic(out / "run.json", run);
  return RunStages(out, stages, RunOptions{o.from, progress});
}

}  // namespace spatialpin

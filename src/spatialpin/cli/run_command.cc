// `spatialpin run`: one command from an image (or a frame folder) to a scene,
// its context, answers, a planned trajectory and an HTML report, each stage
// in OUT/<nn>_<stage>/ and skipped when its inputs did not change.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/commands.h"
#include "spatialpin/cli/output_dir.h"
#include "spatialpin/cli/scene_pipeline.h"
#include "spatialpin/eval/report/run_report.h"
#include "spatialpin/eval/run/run_input.h"
#include "spatialpin/eval/run/run_stages.h"
#include "spatialpin/eval/run/stage_runner.h"
#include "spatialpin/eval/run/tasks_stage.h"
#include "spatialpin/plan/plan_outputs.h"
#include "spatialpin/scene/json_read.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {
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

// What else changes the scene besides the backends and the frame.
nlohmann::json SceneParameters(const SceneFlags& f, const ScenePipeline& pipeline) {
  const auto& t = f.opt.templates;
  return {{"backends", pipeline.Describe()},
          {"shot_angle", f.shot_angle},
          {"depth_lift", f.depth_lift},
          {"one_step", f.one_step},
          {"icosphere_level", t.icosphere_level},
          {"template_weights", {t.weights.alpha, t.weights.beta, t.weights.gamma}},
          {"model_card", f.model_card},
          {"vlm_model", f.vlm ? f.vlm_options.model : ""},
          {"vlm_replay", f.vlm ? f.vlm_options.replay_dir : ""}};
}

bool Inside(const fs::path& path, const fs::path& folder) {
  const fs::path rel = fs::weakly_canonical(path).lexically_relative(fs::weakly_canonical(folder));
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  struct Args {
    std::string input, out, depth, camera, from, plan;
    std::vector<std::string> questions;
    int object = -1;
    uint64_t plan_seed = 1;
    bool force = false, no_video = false, plain = false, tasks = false;
    SceneFlags scene;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Every stage from an image or frame folder to a report: input, scene, context, answers, plan, tasks, "
             "report.html; unchanged stages are skipped on a re-run");
  cmd->add_option("input", a->input, "An image file (PNG, JPEG, ...) or a frame folder")->required();
  cmd->add_option("-o,--out", a->out, "Output folder: OUT/<nn>_<stage>/ and OUT/report.html")->required();
  cmd->add_option("--camera", a->camera, "With an image: its camera.json (K or fov_v_deg, width, height)");
  cmd->add_option("-q,--question", a->questions, "A spatial question; repeat for several")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--plan", a->plan, "A motion plan (text as a model writes it, or .json) to turn into a trajectory");
  cmd->add_option("--object", a->object, "With --plan: the manipulating object id (default: the plan's)");
  cmd->add_option("--plan-seed", a->plan_seed, "With --plan or --tasks: seed for the obstacle clusters and RRT*")
      ->capture_default_str();
  cmd->add_flag("--tasks", a->tasks,
                "Let the VLM propose robot tasks for every object and plan each one (implies --vlm; see --vlm-*)");
  cmd->add_flag("--no-video", a->no_video, "With --plan or --tasks: skip the rendered videos");
  cmd->add_option("--from", a->from, "Re-run this stage and every later one even when unchanged: "
                                     "input | scene | context | answers | plan | tasks | report");
  cmd->add_flag("--plain-progress", a->plain, "Progress as plain lines even on a terminal");
  cmd->add_flag("--force", a->force, "Write into a non-empty folder that holds no earlier run");
  // Here --depth is an image input's depth *file* (it means the sensor depth
  // backend); another depth backend comes from --config.
  AddSceneFlags(cmd, &a->scene);
  cmd->remove_option(cmd->get_option("--depth"));
  cmd->add_option("--depth", a->depth,
                  "With an image: its depth file (.png 16-bit in camera.json's depth_scale_m, default mm; "
                  ".tif float metres); other depth backends: --config");
  cmd->callback([a, cmd] {
    if (!a->depth.empty()) a->scene.depth = "sensor";
    a->scene.vlm = a->scene.vlm || a->tasks;
    const ScenePipeline pipeline(a->scene, *cmd);  // bad backend names fail before anything is written
    RunInput input{fs::absolute(a->input), {}, {}};
    if (!a->depth.empty()) input.depth = fs::absolute(a->depth);
    if (!a->camera.empty()) input.camera = fs::absolute(a->camera);
    const std::vector<fs::path> input_files = RunInputFiles(input);
    if (!a->plan.empty() && !fs::is_regular_file(a->plan)) throw Error(fmt::format("{}: no such plan file", a->plan));
    const fs::path out = fs::absolute(a->out);
    if (fs::exists(out) && Inside(input.source, out))
      throw Error(fmt::format("{}: the input is inside the output folder {}; choose another -o", a->input, a->out));
    PrepareOutputDir(out, "run.json", a->force, fs::is_directory(input.source) ? input.source : fs::path());

    const fs::path frame_dir = StageDir(out, kInput, "input") / "frame";
    const fs::path scene_dir = StageDir(out, kScene, "scene");
    std::vector<StageDef> stages;
    stages.push_back({kInput, "input", input_files, {{"source", input.source.string()}}, "frame folder",
                      [input](const StageContext& ctx) {
                        WriteRunInputFrame(input, ctx.dir / "frame");
                        return FilesUnder(ctx.dir);
                      }});
    std::vector<fs::path> scene_inputs{frame_dir};
    if (!a->scene.config.empty()) scene_inputs.push_back(fs::absolute(a->scene.config));
    stages.push_back({kScene, "scene", scene_inputs, SceneParameters(a->scene, pipeline),
                      BackendText(pipeline.Describe()), [&pipeline, frame_dir](const StageContext& ctx) {
                        SceneResult result = pipeline.Reconstruct(frame_dir, [&ctx](const std::string& what) {
                          if (ctx.progress) ctx.progress->Detail(what);
                        });
                        WriteSceneResult(result, ctx.dir);
                        return FilesUnder(ctx.dir);
                      }});
    stages.push_back({kContext, "context", {scene_dir}, nlohmann::json::object(), "spatial-context text",
                      [scene_dir](const StageContext& ctx) { return WriteContextStage(scene_dir, ctx.dir); }});
    if (!a->questions.empty()) {
      const std::string vlm = pipeline.vlm() ? pipeline.vlm()->Name() : "";
      stages.push_back({kAnswers, "answers", {scene_dir}, {{"questions", a->questions}, {"vlm", vlm}},
                        vlm.empty() ? "geometric" : "geometric, vlm " + vlm,
                        [a, &pipeline, scene_dir](const StageContext& ctx) {
                          VlmAsk ask;
                          std::shared_ptr<VlmPipeline> conversation;
                          if (pipeline.vlm()) {
                            // A new conversation on the saved scene: its context stage, then the questions.
                            conversation = pipeline.LoadOrReconstruct(scene_dir).conversation;
                            ask = [conversation](const std::string& q) { return conversation->Ask(q); };
                          }
                          return WriteAnswersStage(scene_dir, a->questions, ask, ctx.dir, ctx.progress);
                        }});
    }
    if (!a->plan.empty()) {
      PlanStageOptions plan{fs::absolute(a->plan), a->object, a->plan_seed, !a->no_video};
      stages.push_back({kPlan, "plan", {scene_dir, plan.plan_file},
                        {{"object", a->object}, {"seed", a->plan_seed}, {"video", !a->no_video}},
                        "waypoints, RRT* (OMPL), spline smoothing", [plan, scene_dir](const StageContext& ctx) {
                          return WritePlanStage(scene_dir, plan, ctx.dir, ctx.progress);
                        }});
    }
    if (a->tasks) {
      TaskDiscoveryOptions options;
      options.trajectory.seed = a->plan_seed;
      options.video = !a->no_video;
      stages.push_back({kTasks, "tasks", {scene_dir}, {{"seed", a->plan_seed}, {"video", !a->no_video}},
                        "vlm " + pipeline.vlm()->Name() + "; waypoints, RRT* (OMPL), spline smoothing",
                        [&pipeline, options, scene_dir](const StageContext& ctx) {
                          // A new conversation on the saved scene: its context stage, then the task stages.
                          const SceneFolder folder = LoadSceneFolder(scene_dir);
                          const auto conversation = pipeline.ContextConversation(folder.scene, folder.rgb,
                                                                                 scene_dir.string());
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

    RunProgress progress(stderr, !a->plain && RunProgress::IsTerminal(stderr));
    const auto outcomes = RunStages(out, stages, RunOptions{a->from, &progress});
    int ran = 0;
    for (const StageOutcome& o : outcomes) ran += !o.skipped;
    std::printf("run: %d of %zu stages ran, %zu skipped as unchanged\n", ran, outcomes.size(), outcomes.size() - ran);
    std::printf("report: %s\n", (out / "report.html").c_str());
  });
}

}  // namespace spatialpin::cli

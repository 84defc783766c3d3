// `spatialpin run`: one command from an image (or a frame folder) to a scene,
// its context, answers, a planned trajectory and an HTML report, each stage
// in OUT/<nn>_<stage>/ and skipped when its inputs did not change.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "spatialpin/cli/commands.h"
#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/utf8_option.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/run/run_job.h"

namespace spatialpin::cli {

namespace fs = std::filesystem;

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
      ->check(Utf8Text())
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
    const PipelineOptions pipeline_options = ToPipelineOptions(a->scene, *cmd);
    const ScenePipeline pipeline(pipeline_options);  // bad backend names fail before anything is written
    RunJobOptions job;
    job.input = {fs::absolute(a->input), {}, {}};
    if (!a->depth.empty()) job.input.depth = fs::absolute(a->depth);
    if (!a->camera.empty()) job.input.camera = fs::absolute(a->camera);
    job.out = a->out;
    job.questions = a->questions;
    if (!a->plan.empty()) job.plan_file = a->plan;
    job.object = a->object;
    job.plan_seed = a->plan_seed;
    job.tasks = a->tasks;
    job.video = !a->no_video;
    job.from = a->from;
    job.force = a->force;
    RunProgress progress(stderr, !a->plain && RunProgress::IsTerminal(stderr));
    const auto outcomes = RunJob(pipeline, pipeline_options, job, &progress);
    int ran = 0;
    for (const StageOutcome& o : outcomes) ran += !o.skipped;
    std::printf("run: %d of %zu stages ran, %zu skipped as unchanged\n", ran, outcomes.size(), outcomes.size() - ran);
    std::printf("report: %s\n", (fs::absolute(job.out) / "report.html").c_str());
  });
}

}  // namespace spatialpin::cli

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/eval/vqa/pipeline_answerers.h"
#include "spatialpin/eval/vqa/vqa_runner.h"
#include "spatialpin/models/registry.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

void RegisterEvalVqaCommand(CLI::App& eval) {
  struct Args {
    std::string bench, out, answerer = "geometric";
    int jobs = 1;
    bool json = false, force = false;
    SceneFlags flags;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = eval.add_subcommand(
      "vqa", "Answer every question of a benchmark (JSONL, or a synth dataset folder) and score it the paper's way: "
             "qualitative accuracy; for numbers the output rate and the fraction within [0.5x, 2x], [0.75x, 1.33x], "
             "[0.9x, 1.11x] of the truth, plus delta<2, +-25 % and mean relative accuracy");
  cmd->add_option("--bench", a->bench, "Benchmark: a questions .jsonl, or a folder of */questions.jsonl")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--answerer", a->answerer,
                  "geometric: from the 3D scenes alone (the paper's direct-3D baseline) | vlm: the VLM with "
                  "SpatialPIN (after the progressive prompting; two-image questions with both images, both contexts "
                  "and the camera change; implies --vlm) | vlm-only: the VLM alone, the image(s) and the question. "
                  "The VLM answerers need --vlm-replay or a VLM server")
      ->check(CLI::IsMember({"geometric", "vlm", "vlm-only"}));
  cmd->add_option("-j,--jobs", a->jobs, "Scenes reconstructed and questions answered in parallel")
      ->check(CLI::PositiveNumber);
  AddSceneFlags(cmd, &a->flags);
  cmd->add_option("-o,--out", a->out, "Output folder: results.jsonl, scenes.jsonl, summary.json, summary.md")
      ->required();
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  cmd->add_flag("--json", a->json, "Print the summary as JSON instead of the table");
  cmd->callback([a, cmd] {
    const auto questions = vqa::ReadBenchmark(a->bench);
    if (questions.empty()) throw Error(a->bench + ": the benchmark holds no questions");
    a->flags.vlm = a->flags.vlm || a->answerer == "vlm";
    const ScenePipeline pipeline(ToPipelineOptions(a->flags, *cmd));
    // The baseline asks a VLM of its own: the scenes need none.
    const std::unique_ptr<Vlm> baseline = a->answerer == "vlm-only" ? MakeVlm(a->flags.vlm_options) : nullptr;
    PrepareOutputDir(a->out, "summary.json", a->force, a->bench);
    vqa::PipelineScenes scenes(pipeline, baseline.get());
    const vqa::VqaRun run = vqa::RunVqa(questions, std::ref(scenes), scenes.Named(a->answerer), {.jobs = a->jobs});
    nlohmann::json config = pipeline.Describe();
    config["bench"] = a->bench;
    config["answerer"] = a->answerer;
    config["questions"] = questions.size();
    const std::string title =
        fmt::format("{} — {} answerer, ablation {}", a->bench, a->answerer, ToString(pipeline.ablation()));
    vqa::WriteVqaRun(run, a->out, title, config);
    int failed_scenes = 0;
    for (const auto& s : run.scenes) failed_scenes += s.ok ? 0 : 1;
    if (a->json) {
      std::printf("%s\n", vqa::ToJson(run.summary).dump(2).c_str());
    } else {
      std::printf("%s\n", vqa::MarkdownTable(run.summary, title).c_str());
    }
    std::fprintf(stderr, "%zu questions over %zu scenes (%d failed); results in %s/results.jsonl\n", questions.size(),
                 run.scenes.size(), failed_scenes, a->out.c_str());
  });
}

}  // namespace spatialpin::cli

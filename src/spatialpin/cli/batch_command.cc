// `spatialpin batch`: many frames, resumable, sharded.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/utf8_option.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/batch/batch_manifest.h"
#include "spatialpin/batch/batch_runner.h"
#include "spatialpin/util/token_bucket.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/parallel.h"
#include "spatialpin/util/sha256.h"

namespace spatialpin::cli {
namespace {

namespace fs = std::filesystem;

// OUT's marker: a folder holding it is a batch output that may be resumed.
// Shards of one dataset share OUT, so it is written only when absent.
void MarkBatchOutput(const fs::path& out, const fs::path& manifest) {
  const fs::path marker = out / "batch.json";
  if (fs::exists(marker)) return;
  std::ofstream(marker)
      << nlohmann::json({{"schema", "spatialpin-batch/1"}, {"manifest", fs::absolute(manifest).string()}}).dump(1)
      << "\n";
}

std::string Describe(const batch::FrameResult& r) {
  if (!r.ok) return "failed: " + r.reason;
  return fmt::format("ok {:.1f} s, {}/{} objects, {}/{} answered{}", r.seconds, r.objects_ok, r.objects, r.answered,
                     r.questions, r.resumed ? " (finished by an earlier run)" : "");
}

}  // namespace

void RegisterBatchCommand(CLI::App& app) {
  struct Args {
    std::string manifest, out, shard = "0/1";
    int jobs = 1;
    double vlm_rps = 0;
    std::vector<std::string> questions;
    bool force = false;
    SceneFlags scene;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Reconstruct and answer many frames (JSONL manifest or a folder of frame folders); resumable, shardable");
  cmd->add_option("manifest", a->manifest,
                  "JSONL, one {\"frame\": path, \"questions\": [...]} per line (paths relative to it), "
                  "or a folder of frame folders")
      ->required();
  cmd->add_option("-o,--out", a->out, "Output folder: OUT/<frame>/ per frame, OUT/summary.jsonl")->required();
  cmd->add_option("-q,--question", a->questions, "A question asked of every frame; repeat for several")
      ->check(Utf8Text())
      ->expected(1)
      ->check(Utf8Text())
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-j,--jobs", a->jobs, "Frames reconstructed at once")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--shard", a->shard,
                  "i/N: only the frames whose index in name order is i mod N (e.g. $SLURM_ARRAY_TASK_ID/N)")
      ->capture_default_str();
  cmd->add_option("--vlm-rps", a->vlm_rps, "With --vlm: most VLM requests per second over all jobs (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--force", a->force, "Write into a non-empty folder that is no batch output");
  AddSceneFlags(cmd, &a->scene);
  cmd->get_option("--threads")->description("Threads for template matching per frame (default: cores / jobs)");
  cmd->callback([a, cmd] {
    const batch::Shard shard = batch::ParseShard(a->shard);
    if (a->vlm_rps > 0 && !a->scene.vlm) throw Error("--vlm-rps limits the VLM's requests: give it with --vlm");
    const auto items = batch::SelectShard(batch::ReadBatchManifest(a->manifest, a->questions), shard);
    if (cmd->count("--threads") == 0) a->scene.opt.templates.threads = std::max(1, DefaultThreads() / a->jobs);
    const PipelineOptions pipeline_options = ToPipelineOptions(a->scene, *cmd);
    ScenePipeline pipeline(pipeline_options);  // bad backend names fail before anything is written
    std::unique_ptr<TokenBucket> bucket;
    if (a->vlm_rps > 0) {
      bucket = std::make_unique<TokenBucket>(a->vlm_rps);
      pipeline.LimitVlmRate(*bucket);
    }

    batch::BatchOptions options;
    options.jobs = a->jobs;
    options.pipeline = &pipeline;
    options.parameters = SceneParameters(pipeline_options, pipeline);
    if (!pipeline_options.config.empty())
      options.parameters["config_sha256"] = Sha256Hex(ReadFileBytes(fs::absolute(pipeline_options.config)));
    if (shard.count > 1) options.summary_name = fmt::format("summary.shard-{}-of-{}.jsonl", shard.index, shard.count);
    options.on_frame = [](const batch::FrameResult& r, int done, int total) {
      std::fprintf(stderr, "[%d/%d] %s %s\n", done, total, r.name.c_str(), Describe(r).c_str());
    };

    PrepareOutputDir(a->out, "batch.json", a->force, a->manifest);
    MarkBatchOutput(a->out, a->manifest);
    const auto start = std::chrono::steady_clock::now();
    const batch::BatchReport report = batch::RunBatch(items, a->out, options);
    const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60;
    const int failed = report.Failed();
    const int built = static_cast<int>(report.frames.size()) - report.Resumed();
    std::printf(
        "batch: %zu frames (shard %d/%d): %zu ok (%d finished earlier), %d failed; %.1f frames/min; summary %s\n",
        report.frames.size(), shard.index, shard.count, report.frames.size() - failed, report.Resumed(), failed,
        minutes > 0 ? built / minutes : 0.0, (fs::path(a->out) / options.summary_name).c_str());
    std::printf("%s", batch::FailureTable(report).c_str());
    std::fflush(stdout);
    if (failed > 0)
      throw Error(fmt::format("{} of {} frames failed (table above); re-run the same command to retry only them",
                              failed, report.frames.size()));
  });
}

}  // namespace spatialpin::cli

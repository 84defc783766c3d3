#include <cstdio>
#include <memory>
#include <string>

#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/eval/real/real_qa.h"
#include "spatialpin/eval/real/sunrgbd_import.h"
#include "spatialpin/eval/real/ycbv_import.h"
#include "spatialpin/eval/vqa/spatialrgpt_import.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

void RegisterImportCommand(CLI::App& app) {
  struct Args {
    std::string dataset, src, out, images;
    uint64_t seed = 1;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Convert a dataset into frame folders: a real RGB-D sample (ycbv, sunrgbd) with a gt.json per frame for "
      "`eval scene`, or a SpatialRGPT-Bench-style QA file (spatialrgpt) with a bench.jsonl for `eval vqa`; "
      "`import qa` turns imported frames' gt.json into a bench.jsonl of the synth question templates");
  cmd->add_option("dataset", a->dataset, "ycbv | sunrgbd | spatialrgpt | qa")
      ->required()
      ->check(CLI::IsMember({"ycbv", "sunrgbd", "spatialrgpt", "qa"}));
  cmd->add_option("src", a->src,
                  "Dataset folder (e.g. ../shared/data/real/ycbv-scene50-im629); for spatialrgpt the .jsonl file; "
                  "for qa an imported frame folder or a folder of them")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--images", a->images, "spatialrgpt: folder the entries' image_info.file_path is relative to "
                                         "(default: the .jsonl's folder)");
  cmd->add_option("--seed", a->seed, "qa: seed of the question phrasings");
  cmd->add_option("-o,--out", a->out, "Output folder: one frame folder per imported frame (qa: bench.jsonl)")
      ->required();
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  cmd->callback([a] {
    if (a->dataset == "spatialrgpt") {
      const std::filesystem::path jsonl(a->src);
      if (!std::filesystem::is_regular_file(jsonl))
        throw Error(a->src + ": spatialrgpt takes the benchmark .jsonl file, not a folder");
      PrepareOutputDir(a->out, "bench.jsonl", a->force, a->src);
      const auto r = vqa::ImportSpatialRgpt(jsonl, a->images.empty() ? jsonl.parent_path() : std::filesystem::path(a->images), a->out);
      for (const auto& s : r.skipped) std::printf("skipped %s\n", s.c_str());
      std::printf("%s/bench.jsonl: %d questions over %d frames (%zu skipped)\n", a->out.c_str(), r.questions,
                  r.frames, r.skipped.size());
      return;
    }
    if (a->dataset == "qa") {
      PrepareOutputDir(a->out, "bench.jsonl", a->force, a->src);
      const auto r = real::WriteQaBenchmark(a->src, a->out, a->seed);
      for (const auto& s : r.skipped) std::printf("skipped %s\n", s.c_str());
      std::printf("%s/bench.jsonl: %d questions over %zu frames\n", a->out.c_str(), r.questions, r.frames.size());
      return;
    }
    if (!std::filesystem::is_directory(a->src)) throw Error(a->src + ": " + a->dataset + " takes a dataset folder");
    const auto frames = a->dataset == "ycbv" ? real::ImportYcbv(a->src) : real::ImportSunrgbd(a->src);
    // An earlier import of the same data is recognised by its first gt.json.
    PrepareOutputDir(a->out, frames.front().name + "/gt.json", a->force, a->src);
    real::WriteImportedFrames(frames, a->out);
    for (const auto& f : frames)
      std::printf("%s/%s: %zu objects with ground truth\n", a->out.c_str(), f.name.c_str(), f.boxes.size());
  });
}

}  // namespace spatialpin::cli

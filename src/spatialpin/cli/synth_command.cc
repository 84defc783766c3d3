#include <cstdio>
#include <memory>

#include "spatialpin/cli/commands.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/synth/synth_pairs.h"

namespace spatialpin::cli {

void RegisterSynthCommand(CLI::App& app) {
  struct Args {
    std::string out;
    int scenes = 10;
    uint64_t seed = 0;
    bool force = false, json = false, pairs = false;
    int threads = 0;
    synth::SynthOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "synth", "Generate synthetic tabletop scenes with exact ground truth (frame folders, gt.json, questions.jsonl)");
  cmd->add_option("-o,--out", args->out, "Output folder (missing, empty, or a previous synth output)")->required();
  cmd->add_option("--scenes", args->scenes, "Number of scenes")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed: same seed, same bytes")->capture_default_str();
  cmd->add_option("--min-objects", args->options.min_objects, "Fewest objects per scene (1..7)")->capture_default_str();
  cmd->add_option("--max-objects", args->options.max_objects, "Most objects per scene (1..7)")->capture_default_str();
  cmd->add_option("--width", args->options.width, "Image width in pixels")->capture_default_str();
  cmd->add_option("--height", args->options.height, "Image height in pixels")->capture_default_str();
  cmd->add_option("--depth-noise", args->options.depth_noise_rel,
                  "Gaussian depth noise, standard deviation as a fraction of the depth")
      ->capture_default_str();
  cmd->add_option("--depth-scale-error", args->options.depth_scale_error,
                  "Per-scene depth scale factor drawn from [1-E, 1+E] (recorded in gt.json)")
      ->capture_default_str();
  cmd->add_option("--mask-erode", args->options.mask_erode_px, "Erode the written masks by this many pixels")
      ->capture_default_str();
  cmd->add_option("--mask-dilate", args->options.mask_dilate_px, "Dilate the written masks by this many pixels")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores); the output does not depend on it")
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "Replace a previous synth output in the folder");
  cmd->add_flag("--json", args->json, "Print the index (index.json) on stdout");
  cmd->add_flag("--pairs", args->pairs,
                "Write --scenes pairs pair_NNNN/{a,b} of a changed scene (objects moved, turned, tilted; camera "
                "moved) with changes.json and IrSD questions.jsonl");
  cmd->callback([args] {
    const auto index =
        args->pairs
            ? synth::WriteSynthPairs(args->out, args->scenes, args->seed, args->options, args->force, args->threads)
            : synth::WriteSynthDataset(args->out, args->scenes, args->seed, args->options, args->force, args->threads);
    if (args->json) {
      std::printf("%s\n", index.dump(2).c_str());
    } else {
      size_t questions = 0;
      for (const auto& s : index["scenes"]) questions += s["questions"].get<size_t>();
      std::printf("wrote %zu %s and %zu questions to %s\n", index["scenes"].size(), args->pairs ? "pairs" : "scenes",
                  questions, args->out.c_str());
    }
  });
}

}  // namespace spatialpin::cli

#pragma once

// Test support: a few small `spatialpin synth` frames and batch options that
// reconstruct them quickly.

#include <filesystem>

#include "spatialpin/batch/batch_runner.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/scene/reconstruct.h"

namespace spatialpin::batch::testing {

// `scenes` synth frames (160x120, 1-2 objects) in `dir`: scene_0000, ...
inline void WriteSmallSynthFrames(const std::filesystem::path& dir, int scenes, uint64_t seed = 5) {
  synth::SynthOptions options;
  options.width = 160;
  options.height = 120;
  options.min_objects = 1;
  options.max_objects = 2;
  synth::WriteSynthDataset(dir, scenes, seed, options, false, 1);
}

inline ReconstructOptions FastReconstruct() {
  ReconstructOptions options;
  options.templates.icosphere_level = 1;
  options.templates.threads = 1;
  return options;
}

// The scene pipeline with the defaults and FastReconstruct's templates.
inline const ScenePipeline& FastPipeline() {
  static const ScenePipeline pipeline([] {
    PipelineOptions o;
    o.reconstruct = FastReconstruct();
    return o;
  }());
  return pipeline;
}

inline BatchOptions FastOptions() {
  BatchOptions options;
  options.pipeline = &FastPipeline();
  return options;
}

}  // namespace spatialpin::batch::testing

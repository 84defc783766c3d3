#pragma once

// Test support: a few small `spatialpin synth` frames and batch options that
// reconstruct them quickly.

#include <filesystem>

#include "spatialpin/eval/batch/batch_runner.h"
#include "spatialpin/eval/synth/synth_dataset.h"
#include "spatialpin/reason/scene_outputs.h"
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

// The command line's flow is cli/scene_pipeline (above this layer); here the
// bare reconstruction and its outputs.
inline BatchOptions FastOptions() {
  BatchOptions options;
  options.build_scene = [](const std::filesystem::path& frame_dir, const std::filesystem::path& dir) {
    const Frame frame = LoadFrame(frame_dir);
    Scene scene = ReconstructScene(frame, FastReconstruct());
    WriteSceneOutputs(scene, frame.rgb, dir);
    return scene;
  };
  return options;
}

}  // namespace spatialpin::batch::testing

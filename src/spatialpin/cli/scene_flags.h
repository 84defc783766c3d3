#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/pipeline/pipeline_options.h"

namespace spatialpin::cli {

// The flags of `spatialpin scene`, shared by every command that turns a frame
// into a scene (scene, ask, compare, eval vqa, run, batch, serve, tasks, stack).
struct SceneFlags {
  std::string shot_angle;
  bool depth_lift = false;
  ReconstructOptions opt;
  std::string config, depth, intrinsics, model_card, segmenter, detector, inpainter, reconstructor;
  bool one_step = false;
  std::string ablation = "none";
  bool vlm = false;  // run the VLM's progressive prompting (objects, canonicalization, context)
  VlmOptions vlm_options;
};

// Adds the reconstruction, perception and ablation flags; with `with_vlm`
// also --vlm and the --vlm-* connection flags.
void AddSceneFlags(CLI::App* cmd, SceneFlags* flags, bool with_vlm = true);

// The pipeline's options from the parsed flags: a backend flag given on `cmd`
// replaces the config file's entry; one not given leaves it.
PipelineOptions ToPipelineOptions(const SceneFlags& flags, const CLI::App& cmd);

}  // namespace spatialpin::cli

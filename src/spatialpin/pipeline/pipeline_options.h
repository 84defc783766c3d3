#pragma once

#include <optional>
#include <string>

#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/models/registry.h"
#include "spatialpin/reason/ablation.h"
#include "spatialpin/scene/reconstruct.h"

namespace spatialpin {

// Everything that decides how a frame becomes a scene: the same for every
// command, the server, batch and the Python module. A plain struct, so any
// front end can fill it.
struct PipelineOptions {
  ReconstructOptions reconstruct;
  // Fixes the world frame; unset: the VLM's conclusion with a VLM, else the
  // support plane.
  std::optional<ShotAngle> shot_angle;
  std::string config;  // a models config file (models_config.h); empty: none
  // Backend specs; each one set replaces the config file's entry.
  std::optional<std::string> depth, intrinsics, segmenter, detector, inpainter, reconstructor;
  std::string model_card;  // a model card for the depth and intrinsics models
  bool depth_lift = false;  // every object from its depth, even when a mesh is given
  bool two_step = true;     // the paper's occlusion-free segmentation after segmenting
  Ablation ablation = Ablation::kNone;
  // Set: the VLM's progressive prompting (objects, canonicalization, context).
  std::optional<VlmOptions> vlm;
};

}  // namespace spatialpin

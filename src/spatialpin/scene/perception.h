#pragma once

#include <optional>
#include <string>

#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/two_step_segmentation.h"
#include "spatialpin/scene/frame.h"

namespace spatialpin {

// Which perception backends fill in (or replace) what a frame folder gives.
struct PerceptionOptions {
  std::string depth = "sensor";       // sensor | onnx:PATH | kserve:URL#MODEL
  std::string intrinsics = "given";   // given | fov:DEG | exif | onnx:PATH | kserve:URL#MODEL
  std::string segmenter = "files";    // files | box-depth | grabcut
  bool two_step = true;               // the paper's occlusion-free segmentation (Eq. 1) after segmenting
  std::string inpainter = "telea";    // telea | navier-stokes
  ModelOptions models;                // model card, KServe timeouts and retries
};

// Runs the chosen backends on the frame: intrinsics, then depth, then (when
// the segmenter is not "files") masks from each object's 2D box in
// objects.json — visible masks, and with `two_step` the occlusion-free masks
// of Eq. 1. Returns the two-step result (every intermediate image and mask,
// for WriteTwoStepOutputs) when it ran. An object without a box keeps no mask
// and fails later with that reason; the others go on. Unknown backend names
// throw before any model runs.
std::optional<TwoStepResult> ApplyPerception(Frame& frame, const PerceptionOptions& options);

}  // namespace spatialpin

#pragma once

#include <memory>
#include <optional>
#include <string>

#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/inpainter.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/models/models_config.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/scene/two_step_segmentation.h"
#include "spatialpin/scene/frame.h"

namespace spatialpin {

// Which perception backends fill in (or replace) what a frame folder gives;
// each a spec and its model options (card, KServe timeouts and retries).
struct PerceptionOptions {
  BackendChoice depth{"sensor", {}};       // sensor | onnx:… | kserve:URL#MODEL
  BackendChoice intrinsics{"given", {}};   // given | fov:DEG | exif | onnx:… | kserve:URL#MODEL
  // files | rgbd | box-depth | grabcut | onnx:… | kserve:URL#MODEL; files on
  // a frame with depth and boxes but no masks means rgbd.
  BackendChoice segmenter{"files", {}};
  BackendChoice inpainter{"telea", {}};    // telea | ns | onnx:… | kserve:URL#MODEL
  // Empty: box prompts from objects.json. kserve:URL#MODEL: text prompts,
  // each object's description (else name) detected as a box for the segmenter.
  BackendChoice detector{"", {}};
  bool two_step = true;  // the paper's occlusion-free segmentation (Eq. 1) after segmenting
};

// The perception part of a models config file (ModelsConfig).
PerceptionOptions PerceptionFromConfig(const ModelsConfig& config);

// The chosen perception backends, each made once (models loaded, servers
// asked for metadata) when this is built, so a bad name or a missing model
// fails before any frame is read. Apply is const and may run on several
// threads at once (every backend's contract, models/*.h).
class Perception {
 public:
  explicit Perception(const PerceptionOptions& options);
  ~Perception();

  // Runs the backends on the frame: intrinsics, then depth, then (when the
  // segmenter is not "files") masks from each object's prompt — its
  // objects.json box, or with a detector its description — visible masks,
  // and with `two_step` the occlusion-free masks of Eq. 1. Returns the
  // two-step result (every intermediate image and mask, for
  // WriteTwoStepOutputs) when it ran. An object without a prompt keeps no
  // mask and fails later with that reason; the others go on.
  std::optional<TwoStepResult> Apply(Frame& frame) const;

 private:
  PerceptionOptions options_;
  std::unique_ptr<Segmenter> segmenter_;  // null for "files"
  // With "files" and no detector: rgbd for frames with depth and boxes but no masks.
  std::unique_ptr<Segmenter> rgbd_default_;
  std::unique_ptr<Inpainter> inpainter_;
  std::unique_ptr<IntrinsicsEstimator> intrinsics_;  // null for "given": LoadFrame's camera
  std::unique_ptr<DepthEstimator> depth_;            // null for "sensor": LoadFrame's depth
};

}  // namespace spatialpin

#pragma once

#include <memory>
#include <optional>

#include "spatialpin/models/backends/clip_tokenizer.h"
#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/models/box_detector.h"

namespace spatialpin {

// A text-conditioned detector run in-process (OWL-ViT style, TorchScript),
// with Hugging Face OwlViTForObjectDetection's contract: the description is
// tokenized with CLIP's BPE (the card's "tokenizer" files) into
//   <text_ids_name> int64 [1, context_length], <text_mask_name> int64 [1, context_length]
// beside the image (the card's preprocessing), and the model returns
//   <scores_name> [1, P, 1] per-patch scores (logits when output.activation says so),
//   <boxes_name> [1, P, 4] (card box_format, box_normalized; cxcywh in [0, 1] for OWL-ViT).
// One forward per description; boxes come back in image pixels.
class ModelDetector : public BoxDetector {
 public:
  // Throws naming the model when its card's kind is not "boxes" or it names
  // no tokenizer files (or they do not load).
  explicit ModelDetector(std::unique_ptr<ModelRunner> runner);
  std::string Name() const override { return runner_->Name(); }
  std::vector<Detection> Detect(const cv::Mat& bgr, const std::string& text) const override;

 private:
  std::unique_ptr<ModelRunner> runner_;
  std::optional<ClipTokenizer> tokenizer_;
};

}  // namespace spatialpin

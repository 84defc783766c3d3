#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/models/segmenter.h"

namespace spatialpin {

// A box-prompted segmentation model (SAM-style) run in-process (ONNX,
// TorchScript) or on a KServe v2 server: the image and the prompt box
// (written as the card's box_format, box_normalized, box_shape; SAM's corner
// points come with labels 2 and 3 as box_labels_name) in; mask logits or
// probabilities over the whole model input out (...xKxhxw, any h and w; of K
// masks the one scoring highest in the card's select_by output), the
// content's part resized to the image and cut at the card's threshold.
//
// With a decoder (SAM's image encoder + prompt decoder) the image is encoded
// once and the decoder runs per box on the encoder's outputs; the last
// image's encoding is kept, so the objects of one image cost one encoding.
class ModelSegmenter : public Segmenter {
 public:
  // Throws naming the model when its card's output kind is not "mask".
  explicit ModelSegmenter(std::unique_ptr<ModelRunner> runner, std::unique_ptr<ModelRunner> decoder = nullptr);
  std::string Name() const override { return runner_->Name(); }
  // Throws naming the model and the object without a box prompt, or when
  // the output is not masks.
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const override;

 private:
  std::vector<NamedBlob> Encoding(const cv::Mat& bgr) const;
  std::unique_ptr<ModelRunner> runner_, decoder_;
  mutable std::mutex cache_mutex_;
  mutable uint64_t cached_hash_ = 0;
  mutable std::vector<NamedBlob> cached_;
};

}  // namespace spatialpin

#pragma once

#include <memory>

#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/models/inpainter.h"

namespace spatialpin {

// A LaMa-style inpainting model run in-process (ONNX) or on a KServe v2
// server: the image and the hole mask (the card's mask_hole_value marks the
// hole) in, a 1x3xhxw image out, read back with the card's output scale,
// shift and channel order, resized to the image. Only the masked pixels take
// the model's values; every other pixel is the input's. With the card's
// crop_margin the model runs on the hole's surroundings only (big-lama on a
// crop: "resize": "native", "multiple_of": 8).
class ModelInpainter : public Inpainter {
 public:
  // Throws naming the model when its card's output kind is not "image".
  explicit ModelInpainter(std::unique_ptr<ModelRunner> runner);
  std::string Name() const override { return runner_->Name(); }
  cv::Mat Inpaint(const cv::Mat& bgr, const cv::Mat& mask) const override;

 private:
  std::unique_ptr<ModelRunner> runner_;
};

}  // namespace spatialpin

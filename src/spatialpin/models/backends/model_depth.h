#pragma once

#include <memory>

#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/models/depth_estimator.h"

namespace spatialpin {

// Depth from a model (ONNX or KServe): its raw map turned into metres by the
// card and resized to the image.
class ModelDepth : public DepthEstimator {
 public:
  // Throws naming the model when the card's output is not a depth kind.
  explicit ModelDepth(std::unique_ptr<ModelRunner> runner);
  std::string Name() const override { return runner_->Name(); }
  cv::Mat Estimate(const cv::Mat& bgr, const cv::Mat& sensor_depth_m, const PinholeCamera* camera) const override;

 private:
  std::unique_ptr<ModelRunner> runner_;
};

}  // namespace spatialpin

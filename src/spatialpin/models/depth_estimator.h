#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/models/model_options.h"

namespace spatialpin {

// Metric depth for one image, from whichever backend the user chose.
// Thread safety: every method is const and may be called from several
// threads at once on one instance (serve and batch share one per process);
// an implementation that holds mutable state guards it itself.
class DepthEstimator {
 public:
  virtual ~DepthEstimator() = default;
  // Backend and model, for messages ("onnx depth model a.onnx").
  virtual std::string Name() const = 0;
  // CV_32F metres, the size of `bgr`, 0 = invalid. `sensor_depth_m` is the
  // frame folder's depth (empty when none); `camera` may be null. Throws
  // spatialpin::Error naming the backend, the model and the problem.
  virtual cv::Mat Estimate(const cv::Mat& bgr, const cv::Mat& sensor_depth_m, const PinholeCamera* camera) const = 0;
};


}  // namespace spatialpin

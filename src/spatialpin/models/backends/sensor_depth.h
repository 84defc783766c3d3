#pragma once

#include "spatialpin/models/depth_estimator.h"

namespace spatialpin {

// The frame folder's own depth (a depth camera), aligned to the image.
class SensorDepth : public DepthEstimator {
 public:
  std::string Name() const override { return "sensor depth"; }
  cv::Mat Estimate(const cv::Mat& bgr, const cv::Mat& sensor_depth_m, const PinholeCamera* camera) const override;
};

}  // namespace spatialpin

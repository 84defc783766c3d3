#include "spatialpin/models/backends/sensor_depth.h"

#include <opencv2/imgproc.hpp>

#include "spatialpin/image/image_io.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

cv::Mat SensorDepth::Estimate(const cv::Mat& bgr, const cv::Mat& sensor_depth_m, const PinholeCamera*) const {
  if (sensor_depth_m.empty())
    throw Error("sensor depth: the frame folder has no depth.png or depth.tiff; choose --depth onnx:PATH or "
                "kserve:URL#MODEL");
  if (sensor_depth_m.type() != CV_32FC1) throw Error("sensor depth: expected CV_32F metres");
  cv::Mat depth = SanitizeDepth(sensor_depth_m);
  if (depth.size() == bgr.size()) return depth;
  cv::Mat resized;  // nearest: no blending across depth edges or into invalid pixels
  cv::resize(depth, resized, bgr.size(), 0, 0, cv::INTER_NEAREST);
  return resized;
}

}  // namespace spatialpin

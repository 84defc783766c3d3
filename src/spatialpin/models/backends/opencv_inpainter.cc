#include "spatialpin/models/backends/opencv_inpainter.h"

#include <fmt/format.h>
#include <opencv2/photo.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {

OpenCvInpainter::OpenCvInpainter(Method method, double radius_px) : method_(method), radius_px_(radius_px) {
  if (!(radius_px > 0)) throw Error(fmt::format("{}: radius must be positive, got {}", Name(), radius_px));
}

std::string OpenCvInpainter::Name() const {
  return method_ == Method::kTelea ? "opencv-telea" : "opencv-navier-stokes";
}

cv::Mat OpenCvInpainter::Inpaint(const cv::Mat& bgr, const cv::Mat& mask) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error(fmt::format("{}: image must be 8-bit BGR", Name()));
  if (mask.size() != bgr.size() || mask.type() != CV_8UC1) {
    throw Error(fmt::format("{}: mask must be 8-bit single-channel of the image's size", Name()));
  }
  cv::Mat out;
  cv::inpaint(bgr, mask, out, radius_px_, method_ == Method::kTelea ? cv::INPAINT_TELEA : cv::INPAINT_NS);
  return out;
}

}  // namespace spatialpin

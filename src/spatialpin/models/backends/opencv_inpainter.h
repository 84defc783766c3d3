#pragma once

#include "spatialpin/models/inpainter.h"

namespace spatialpin {

// cv::inpaint: Telea's fast marching method or the Navier–Stokes based one.
class OpenCvInpainter : public Inpainter {
 public:
  enum class Method { kTelea, kNavierStokes };
  // `radius_px`: neighbourhood each filled pixel draws from (> 0).
  explicit OpenCvInpainter(Method method = Method::kTelea, double radius_px = 5.0);

  std::string Name() const override;
  cv::Mat Inpaint(const cv::Mat& bgr, const cv::Mat& mask) const override;

 private:
  Method method_;
  double radius_px_;
};

}  // namespace spatialpin

#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/models/model_options.h"

namespace spatialpin {

// Fills the masked pixels of an image from the rest of it.
// Thread safety: every method is const and may be called from several
// threads at once on one instance (serve and batch share one per process);
// an implementation that holds mutable state guards it itself.
class Inpainter {
 public:
  virtual ~Inpainter() = default;
  virtual std::string Name() const = 0;
  // `bgr` CV_8UC3, `mask` CV_8U of the same size (nonzero = fill). Returns a
  // new CV_8UC3 image equal to `bgr` outside the mask.
  virtual cv::Mat Inpaint(const cv::Mat& bgr, const cv::Mat& mask) const = 0;
};


}  // namespace spatialpin

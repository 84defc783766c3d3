#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/models/model_options.h"

namespace spatialpin {

// What an intrinsics backend may look at.
struct IntrinsicsInput {
  cv::Mat bgr;                              // the image (CV_8UC3)
  std::filesystem::path image_path;         // its file, for EXIF; may be empty
  std::optional<PinholeCamera> given;       // K or FOV from camera.json, when known
};

// The camera of one image, from whichever backend the user chose.
// Thread safety: every method is const and may be called from several
// threads at once on one instance (serve and batch share one per process);
// an implementation that holds mutable state guards it itself.
class IntrinsicsEstimator {
 public:
  virtual ~IntrinsicsEstimator() = default;
  virtual std::string Name() const = 0;
  // A camera sized to input.bgr. Throws spatialpin::Error naming the backend
  // and the problem.
  virtual PinholeCamera Estimate(const IntrinsicsInput& input) const = 0;
};


}  // namespace spatialpin

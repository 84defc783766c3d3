#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/models/depth_estimator.h"  // ModelOptions

namespace spatialpin {

// What an intrinsics backend may look at.
struct IntrinsicsInput {
  cv::Mat bgr;                              // the image (CV_8UC3)
  std::filesystem::path image_path;         // its file, for EXIF; may be empty
  std::optional<PinholeCamera> given;       // K or FOV from camera.json, when known
};

// The camera of one image, from whichever backend the user chose.
class IntrinsicsEstimator {
 public:
  virtual ~IntrinsicsEstimator() = default;
  virtual std::string Name() const = 0;
  // A camera sized to input.bgr. Throws spatialpin::Error naming the backend
  // and the problem.
  virtual PinholeCamera Estimate(const IntrinsicsInput& input) const = 0;
};

// `spec` is given | fov:DEGREES | exif | onnx:PATH | kserve:URL#MODEL.
// "given" uses input.given; "fov:60" a fixed vertical FOV; ONNX and KServe
// models return the vertical FOV (their card as for MakeDepthEstimator).
std::unique_ptr<IntrinsicsEstimator> MakeIntrinsicsEstimator(const std::string& spec,
                                                             const ModelOptions& options = {});

}  // namespace spatialpin

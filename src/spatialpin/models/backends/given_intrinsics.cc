#include "spatialpin/models/backends/given_intrinsics.h"

#include <cmath>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

std::string GivenIntrinsics::Name() const {
  return fov_v_rad_ ? fmt::format("fixed vertical FOV {:.3g} deg", *fov_v_rad_ * 180 / M_PI) : "given intrinsics";
}

PinholeCamera GivenIntrinsics::Estimate(const IntrinsicsInput& input) const {
  if (input.bgr.empty()) throw Error(Name() + ": no image");
  if (fov_v_rad_) return PinholeCamera::FromVerticalFov(*fov_v_rad_, input.bgr.cols, input.bgr.rows);
  if (!input.given)
    throw Error("given intrinsics: the frame folder has no camera.json; choose --intrinsics fov:DEG, exif, "
                "onnx:PATH or kserve:URL#MODEL");
  if (input.given->width != input.bgr.cols || input.given->height != input.bgr.rows)
    throw Error(fmt::format("given intrinsics: camera is {}x{} but the image is {}x{}", input.given->width,
                            input.given->height, input.bgr.cols, input.bgr.rows));
  input.given->Validate("given intrinsics");
  return *input.given;
}

}  // namespace spatialpin

#pragma once

#include <optional>

#include "spatialpin/models/backends/exif_focal.h"
#include "spatialpin/models/intrinsics_estimator.h"

namespace spatialpin {

// Focal length from the image file's EXIF: FocalLengthIn35mmFilm (by the
// 43.27 mm diagonal of 36x24 film), else FocalLength with the sensor width
// (given, or from FocalPlaneXResolution). Square pixels, centred principal point.
class ExifIntrinsics : public IntrinsicsEstimator {
 public:
  explicit ExifIntrinsics(std::optional<double> sensor_width_mm = std::nullopt) : sensor_width_mm_(sensor_width_mm) {}
  std::string Name() const override { return "exif intrinsics"; }
  PinholeCamera Estimate(const IntrinsicsInput& input) const override;

 private:
  std::optional<double> sensor_width_mm_;
};

// The focal length in pixels for a width x height image; throws naming
// `what` when the tags do not determine it.
double ExifFocalPixels(const ExifFocal& f, int width, int height, std::optional<double> sensor_width_mm,
                       const std::string& what);

}  // namespace spatialpin

#include "spatialpin/models/backends/exif_intrinsics.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

double ExifFocalPixels(const ExifFocal& f, int width, int height, std::optional<double> sensor_width_mm,
                       const std::string& what) {
  const double long_side = std::max(width, height);
  if (f.focal_35mm) return *f.focal_35mm * std::hypot(width, height) / std::hypot(36.0, 24.0);
  if (!f.focal_length_mm || *f.focal_length_mm <= 0)
    throw Error(what + ": EXIF has neither FocalLengthIn35mmFilm nor FocalLength; choose another --intrinsics");
  if (sensor_width_mm) return *f.focal_length_mm * long_side / *sensor_width_mm;
  if (f.focal_plane_x_res && *f.focal_plane_x_res > 0) {
    // Pixels per mm on the sensor at the resolution the camera recorded, rescaled to this image.
    const double px_per_mm = *f.focal_plane_x_res / f.focal_plane_unit_mm.value_or(25.4);
    const double recorded_width = f.pixel_x_dimension.value_or(long_side);
    return *f.focal_length_mm * px_per_mm * long_side / recorded_width;
  }
  throw Error(what + ": EXIF FocalLength needs the sensor size (no FocalPlaneXResolution); use "
                     "--intrinsics exif:SENSOR_WIDTH_MM");
}

PinholeCamera ExifIntrinsics::Estimate(const IntrinsicsInput& input) const {
  const std::string what = fmt::format("exif intrinsics of {}", input.image_path.string());
  if (input.image_path.empty()) throw Error("exif intrinsics: no image file to read EXIF from");
  if (input.bgr.empty()) throw Error(what + ": no image");
  const ExifFocal tags = ReadExifFocal(ReadFileBytes(input.image_path), what);
  const int w = input.bgr.cols, h = input.bgr.rows;
  const double f = ExifFocalPixels(tags, w, h, sensor_width_mm_, what);
  return PinholeCamera::FromVerticalFov(2 * std::atan(h / (2 * f)), w, h);
}

}  // namespace spatialpin

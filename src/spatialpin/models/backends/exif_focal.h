#pragma once

#include <optional>
#include <string>

namespace spatialpin {

// The focal-length tags of a JPEG's Exif block (APP1 "Exif\0\0", TIFF
// header in either byte order, IFD0 -> Exif IFD 0x8769).
struct ExifFocal {
  std::optional<double> focal_length_mm;        // 0x920A FocalLength (RATIONAL)
  std::optional<double> focal_35mm;             // 0xA405 FocalLengthIn35mmFilm (SHORT), 0 = unknown
  std::optional<double> focal_plane_x_res;      // 0xA20E FocalPlaneXResolution, pixels per unit
  std::optional<double> focal_plane_unit_mm;    // 0xA210 FocalPlaneResolutionUnit as mm (2 inch, 3 cm, 4 mm, 5 um)
  std::optional<double> pixel_x_dimension;      // 0xA002 the width those tags refer to
};

// Reads the tags from JPEG file bytes; absent tags stay empty. Throws
// spatialpin::Error naming `what` when the bytes are not a JPEG or the
// Exif block is truncated or malformed. A JPEG without Exif gives {}.
ExifFocal ReadExifFocal(const std::string& jpeg, const std::string& what);

}  // namespace spatialpin

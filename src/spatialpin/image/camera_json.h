#pragma once

#include <filesystem>
#include <optional>

#include "spatialpin/geometry/camera.h"

namespace spatialpin {

// What camera.json holds:
//   {"K": [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]  or  "fov_v_deg": f,
//    "width": W, "height": H, "depth_scale_m": s (optional)}
// When both K and fov_v_deg are given they must agree (within 0.1 degree);
// K wins. fov_v_deg alone puts the principal point at the image centre.
struct CameraFile {
  PinholeCamera camera;
  std::optional<double> depth_scale_m;  // metres per unit of a 16-bit depth PNG
};

// Throws spatialpin::Error naming the file and the field when it is missing,
// not JSON, or holds an unusable camera (PinholeCamera::Validate).
CameraFile ReadCameraJson(const std::filesystem::path& path);
// Writes K, fov_v_deg, width, height and depth_scale_m (when given), atomically.
void WriteCameraJson(const std::filesystem::path& path, const CameraFile& file);

}  // namespace spatialpin

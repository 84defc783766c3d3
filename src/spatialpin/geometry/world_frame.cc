#include "spatialpin/geometry/world_frame.h"

#include <algorithm>
#include <cctype>

namespace spatialpin {

std::string ToString(ShotAngle a) {
  switch (a) {
    case ShotAngle::kHorizontal: return "horizontal";
    case ShotAngle::kTopDown: return "top-down";
    case ShotAngle::kBottomUp: return "bottom-up";
  }
  return "horizontal";
}

std::optional<ShotAngle> ParseShotAngle(const std::string& text) {
  std::string t;
  for (char c : text) {
    if (std::isalpha(static_cast<unsigned char>(c))) t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (t == "horizontal") return ShotAngle::kHorizontal;
  if (t == "topdown") return ShotAngle::kTopDown;
  if (t == "bottomup") return ShotAngle::kBottomUp;
  return std::nullopt;
}

Rigid3 WorldFromCameraForShotAngle(ShotAngle angle) {
  Eigen::Matrix3d r;  // rows: world axes expressed in camera coordinates
  switch (angle) {
    case ShotAngle::kHorizontal: r << 1, 0, 0, 0, 0, 1, 0, -1, 0; break;
    case ShotAngle::kTopDown: r << 1, 0, 0, 0, -1, 0, 0, 0, -1; break;
    case ShotAngle::kBottomUp: r << 1, 0, 0, 0, 1, 0, 0, 0, 1; break;
  }
  return Rigid3(r, Eigen::Vector3d::Zero());
}

Rigid3 WorldFromCameraForUp(const Eigen::Vector3d& up_camera) {
  const Eigen::Vector3d z = up_camera.normalized();
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ() - z * z.z();
  if (y.norm() < 1e-6) {
    // Looking straight down (up) the forward axis vanishes: take image up
    // (down), the limit of an ever steeper camera, matching the shot-angle frames.
    y = (z.z() < 0 ? -1.0 : 1.0) * Eigen::Vector3d::UnitY();
    y -= z * z.dot(y);
  }
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  return Rigid3(r, Eigen::Vector3d::Zero());
}

}  // namespace spatialpin

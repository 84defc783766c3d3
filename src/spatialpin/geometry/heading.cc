#include "spatialpin/geometry/heading.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace spatialpin {

namespace {
constexpr double kDistinctWd = 0.15;
}  // namespace

Eigen::Matrix3d RotationAboutZ(double rad) {
  return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

double YawOf(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0) - r(0, 1), r(0, 0) + r(1, 1)); }

bool DistinctWd(const Eigen::Vector3d& s) { return std::abs(s.x() - s.y()) > kDistinctWd * std::max(s.x(), s.y()); }

double YawPeriod(const Eigen::Vector3d& size_m) { return DistinctWd(size_m) ? std::numbers::pi : std::numbers::pi / 2; }

double PitchOf(const Rigid3& world_from_camera) {
  return std::asin(std::clamp(-world_from_camera.RotationMatrix().col(2).z(), -1.0, 1.0));
}

double TurnAboutOwnAxis(const Eigen::Matrix3d& axes_a, const Eigen::Matrix3d& axes_b, int axis) {
  const Eigen::Vector3d n = axes_a.col(axis), h = axes_b.col(2);
  const Eigen::Vector3d in_plane = h - h.dot(n) * n;
  if (in_plane.norm() < 1e-9) return std::numbers::pi / 2;  // H now lies along that axis
  return std::acos(std::clamp(in_plane.normalized().dot(axes_a.col(2)), -1.0, 1.0));
}

double LeanAlong(const Eigen::Vector3d& up, int axis) { return std::atan2(up(axis), up.z()); }

}  // namespace spatialpin

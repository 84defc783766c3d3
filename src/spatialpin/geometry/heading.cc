#include "spatialpin/geometry/heading.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace spatialpin {

namespace {
constexpr double kDistinctWd = 0.15;
}  // namespace

double YawOf(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0) - r(0, 1), r(0, 0) + r(1, 1)); }

bool DistinctWd(const Eigen::Vector3d& s) { return std::abs(s.x() - s.y()) > kDistinctWd * std::max(s.x(), s.y()); }

double YawPeriod(const Eigen::Vector3d& size_m) { return DistinctWd(size_m) ? std::numbers::pi : std::numbers::pi / 2; }

double PitchOf(const Rigid3& world_from_camera) {
  return std::asin(std::clamp(-world_from_camera.RotationMatrix().col(2).z(), -1.0, 1.0));
}

}  // namespace spatialpin

#include "spatialpin/render/view_sphere.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

Rigid3 CameraLookingAt(const Eigen::Vector3d& center, const Eigen::Vector3d& direction, double distance_m) {
  if (!direction.allFinite() || direction.norm() < 1e-12 || !center.allFinite())
    throw Error(fmt::format("CameraLookingAt: view direction ({}, {}, {}) must be finite and non-zero",
                            direction.x(), direction.y(), direction.z()));
  if (!(distance_m > 0) || !std::isfinite(distance_m))
    throw Error(fmt::format("CameraLookingAt: distance {} m must be positive", distance_m));
  const Eigen::Vector3d forward = -direction.normalized();
  const Eigen::Vector3d up = std::abs(forward.z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  // OpenCV camera axes in the object frame: x right, y down, z forward.
  const Eigen::Vector3d x = forward.cross(up).normalized();
  const Eigen::Vector3d y = forward.cross(x);
  Eigen::Matrix3d object_from_camera_rotation;
  object_from_camera_rotation << x, y, forward;
  const Eigen::Vector3d camera_center = center + distance_m * direction.normalized();
  const Eigen::Matrix3d r = object_from_camera_rotation.transpose();
  return Rigid3(r, -(r * camera_center));
}

double FillingDistance(double radius_m, const PinholeCamera& camera) {
  if (!(radius_m > 0) || !std::isfinite(radius_m))
    throw Error(fmt::format("FillingDistance: radius {} m must be positive", radius_m));
  camera.Validate("FillingDistance");
  // The silhouette of a sphere seen under half-angle a has radius f tan(a).
  const double tan_half = std::min(camera.width / (2.0 * camera.fx), camera.height / (2.0 * camera.fy));
  return radius_m / std::sin(std::atan(tan_half));
}

}  // namespace spatialpin

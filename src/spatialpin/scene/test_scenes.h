#pragma once

// Small synthetic observations for the scene-stage tests: meshes rendered
// with the project's rasterizer under a known pose.

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"
#include "spatialpin/render/rasterizer.h"

namespace spatialpin::testing {

inline PinholeCamera TestCamera() { return PinholeCamera::FromVerticalFov(55.0 * M_PI / 180.0, 320, 240); }

inline RenderResult RenderOne(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera) {
  RenderItem item;
  item.mesh = &mesh;
  item.camera_from_object = camera_from_object;
  RenderLayers layers;
  layers.depth = true;
  layers.ids = true;
  return Render({item}, camera, layers);
}

inline Eigen::Quaterniond Rot(double deg, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()));
}

// Smallest angle between two rotations of a box with distinct extents, over
// the box's symmetries (the 4 proper rotations that keep every axis's line).
inline double BoxRotationErrorDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  double best = 1e9;
  for (int s = 0; s < 4; ++s) {
    Eigen::Vector3d signs(s & 1 ? -1 : 1, s & 2 ? -1 : 1, 1);
    signs.z() = signs.x() * signs.y();
    const Eigen::Matrix3d bs = b * signs.asDiagonal();
    const double c = std::clamp(((a.transpose() * bs).trace() - 1.0) / 2.0, -1.0, 1.0);
    best = std::min(best, std::acos(c) * 180.0 / M_PI);
  }
  return best;
}

}  // namespace spatialpin::testing

#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "spatialpin/scene/scene.h"

namespace spatialpin {

// A moving object's path for the maps: world positions and how long it takes.
struct MapPath {
  int object = -1;
  std::vector<Eigen::Vector3d> points_m;
  double duration_s = 0;
};

// Inline SVG drawings of a scene in its world frame, for the report. Each ok
// object is the outline of its oriented box (pose and W×D×H) projected on the
// view plane — the convex hull of its 8 corners — labelled with its id; the
// camera (the world origin) is marked, and a 10 cm bar gives the scale. With
// `path`, the path is drawn over the objects and a dot moves along it
// (SMIL animateMotion, no script).
//   TopDownSvg:  x to the right, y (away from the camera) up the page
//   SideViewSvg: x to the right, z (up) up the page
std::string TopDownSvg(const Scene& scene, const std::optional<MapPath>& path = std::nullopt);
std::string SideViewSvg(const Scene& scene, const std::optional<MapPath>& path = std::nullopt);

// The 8 corners of an object's box in world coordinates.
std::vector<Eigen::Vector3d> BoxCorners(const SceneObject& object);

}  // namespace spatialpin

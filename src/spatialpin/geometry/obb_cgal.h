#pragma once

#include <vector>

#include <Eigen/Core>

namespace spatialpin::internal {

// CGAL's answers for MinimalObb (obb.h), which is what to call instead;
// they live alone in obb_cgal.cc because CGAL is costly to compile.

// Axes (columns, orthonormal, right-handed) of CGAL's optimal oriented
// bounding box of at least 4 finite points spanning 3D, searched with a
// CGAL::Random seeded by `seed`.
Eigen::Matrix3d CgalMinimalBoxAxes(const std::vector<Eigen::Vector3d>& points, unsigned int seed);

// Unit direction of one side of the minimum-area rectangle holding the 2D
// points (CGAL::min_rectangle_2 on their convex hull); (1, 0) when the hull
// has no area.
Eigen::Vector2d CgalMinimalRectangleDirection(const std::vector<Eigen::Vector2d>& points);

}  // namespace spatialpin::internal

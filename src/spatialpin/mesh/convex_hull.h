#pragma once

#include <vector>

#include <Eigen/Core>

#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// Closed, outward-facing convex hull of a point set (CGAL's quickhull in its
// own translation unit, convex_hull_cgal.cc). Throws spatialpin::Error when
// the points are fewer than 4 or coplanar.
TriangleMesh ConvexHull(const std::vector<Eigen::Vector3d>& points);

}  // namespace spatialpin

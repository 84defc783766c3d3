// The only translation unit that includes CGAL (about 22 s and 1.3 GB to
// compile; CMake builds it with -O2 even in Debug because the optimiser makes
// it ~200x faster).
#include "spatialpin/geometry/obb_cgal.h"

// Our targets link CGAL::CGAL without CGAL::Eigen3_support, which is what
// would define this; the optimal-box traits need it to exist.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED
#endif
#include <CGAL/Aff_transformation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/min_quadrilateral_2.h>
#include <CGAL/optimal_bounding_box.h>

namespace spatialpin::internal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Eigen::Matrix3d CgalMinimalBoxAxes(const std::vector<Eigen::Vector3d>& points, unsigned int seed) {
  std::vector<Kernel::Point_3> cgal_points;
  cgal_points.reserve(points.size());
  for (const auto& p : points) cgal_points.emplace_back(p.x(), p.y(), p.z());
  // The transformation rotates the points so that their optimal box is axis
  // aligned; a fixed random_seed replaces CGAL's global generator so the
  // evolutionary search is repeatable.
  Kernel::Aff_transformation_3 aligned_from_world;
  CGAL::oriented_bounding_box(cgal_points, aligned_from_world, CGAL::parameters::random_seed(seed));
  Eigen::Matrix3d rotation;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation(r, c) = CGAL::to_double(aligned_from_world.m(r, c));
  }
  // Rows of aligned_from_world are the box axes in world coordinates.
  Eigen::Matrix3d axes = rotation.transpose();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // QR may return a reflection
  return axes;
}

Eigen::Vector2d CgalMinimalRectangleDirection(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Kernel::Point_2> cgal_points, hull;
  cgal_points.reserve(points.size());
  for (const auto& p : points) cgal_points.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(cgal_points.begin(), cgal_points.end(), std::back_inserter(hull));
  if (hull.size() < 3) return Eigen::Vector2d::UnitX();
  std::vector<Kernel::Point_2> corners;
  CGAL::min_rectangle_2(hull.begin(), hull.end(), std::back_inserter(corners));
  const Eigen::Vector2d side(CGAL::to_double(corners[1].x() - corners[0].x()),
                             CGAL::to_double(corners[1].y() - corners[0].y()));
  return side.norm() > 0 ? Eigen::Vector2d(side.normalized()) : Eigen::Vector2d::UnitX();
}

}  // namespace spatialpin::internal

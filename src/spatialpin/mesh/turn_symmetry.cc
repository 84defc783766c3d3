#include "spatialpin/mesh/turn_symmetry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include <Eigen/Geometry>

namespace spatialpin {

bool TurnInvisibleAbout(const TriangleMesh& mesh_world, const Eigen::Vector3d& center_world,
                        const Eigen::Vector3d& axis_world, int sectors, double tolerance) {
  if (mesh_world.empty() || sectors < 3) return false;
  const Eigen::Vector3d axis = axis_world.normalized();
  // Any two directions across the axis.
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  std::vector<double> farthest(sectors, -1);
  for (const Eigen::Vector3f& v : mesh_world.vertices) {
    const Eigen::Vector3d d = v.cast<double>() - center_world;
    const double x = d.dot(u), y = d.dot(w);
    const double r = std::hypot(x, y);
    if (r == 0) continue;
    const double angle = std::atan2(y, x) + std::numbers::pi;  // [0, 2 pi]
    const int s = std::min(sectors - 1, static_cast<int>(angle / (2 * std::numbers::pi) * sectors));
    farthest[s] = std::max(farthest[s], r);
  }
  if (*std::min_element(farthest.begin(), farthest.end()) <= 0) return false;
  const auto [lo, hi] = std::minmax_element(farthest.begin(), farthest.end());
  const double mean = std::accumulate(farthest.begin(), farthest.end(), 0.0) / sectors;
  return (*hi - *lo) <= tolerance * mean;
}

}  // namespace spatialpin

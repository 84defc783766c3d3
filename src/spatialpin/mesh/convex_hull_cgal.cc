// All CGAL includes of the convex hull live here: one heavy translation unit,
// compiled with -O2 always (see CMakeLists.txt).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <unordered_map>

#include "spatialpin/mesh/convex_hull.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

TriangleMesh ConvexHull(const std::vector<Eigen::Vector3d>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  using Mesh = CGAL::Surface_mesh<Point>;
  if (points.size() < 4) throw Error("convex hull: fewer than 4 points");
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  Mesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  if (hull.number_of_faces() < 4) throw Error("convex hull: the points are coplanar or collinear");

  TriangleMesh out;
  std::unordered_map<Mesh::Vertex_index::size_type, int> index;
  for (auto v : hull.vertices()) {
    const Point& p = hull.point(v);
    index[v.idx()] = static_cast<int>(out.vertices.size());
    out.vertices.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  for (auto f : hull.faces()) {
    Eigen::Vector3i tri;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      if (k < 3) tri[k] = index.at(v.idx());
      ++k;
    }
    if (k == 3) out.faces.push_back(tri);
  }
  return out;
}

}  // namespace spatialpin

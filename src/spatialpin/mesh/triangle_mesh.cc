#include "spatialpin/mesh/triangle_mesh.h"

#include <limits>

namespace spatialpin {

Eigen::Vector3d TriangleMesh::Centroid() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& v : vertices) sum += v.cast<double>();
  return vertices.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(vertices.size()));
}

void TriangleMesh::Transform(const Sim3& b_from_a) {
  const Eigen::Matrix3d sr = b_from_a.scale * b_from_a.rotation.toRotationMatrix();
  for (auto& v : vertices) v = (sr * v.cast<double>() + b_from_a.translation).cast<float>();
}

TriangleMesh TriangleMesh::Transformed(const Sim3& b_from_a) const {
  TriangleMesh m = *this;
  m.Transform(b_from_a);
  return m;
}

void TriangleMesh::Append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  const bool colors = (HasColors() || vertices.empty()) && other.HasColors();
  if (!colors) vertex_colors.clear();
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  if (colors) vertex_colors.insert(vertex_colors.end(), other.vertex_colors.begin(), other.vertex_colors.end());
  for (const auto& f : other.faces) faces.push_back(f + Eigen::Vector3i::Constant(offset));
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> TriangleMesh::Bounds() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v.cast<double>());
    hi = hi.cwiseMax(v.cast<double>());
  }
  return {lo, hi};
}

double TriangleMesh::Volume() const {
  double six_v = 0;
  for (const auto& f : faces) {
    const Eigen::Vector3d a = vertices[f[0]].cast<double>(), b = vertices[f[1]].cast<double>(),
                          c = vertices[f[2]].cast<double>();
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

}  // namespace spatialpin

#pragma once

#include <vector>

#include <Eigen/Core>

#include "spatialpin/geometry/rigid3.h"

namespace spatialpin {

// An indexed triangle mesh in metres. Faces are counter-clockwise seen from
// outside. Colours, when present, are per vertex in [0, 1].
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> faces;
  std::vector<Eigen::Vector3f> vertex_colors;

  bool empty() const { return vertices.empty() || faces.empty(); }
  bool HasColors() const { return !vertex_colors.empty() && vertex_colors.size() == vertices.size(); }

  Eigen::Vector3d Centroid() const;  // mean of the vertices
  void Transform(const Sim3& b_from_a);
  void Append(const TriangleMesh& other);
  TriangleMesh Transformed(const Sim3& b_from_a) const;
  // Axis-aligned bounds (min, max).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> Bounds() const;
  // Signed volume by the divergence theorem (positive for a closed, outward mesh).
  double Volume() const;
};

}  // namespace spatialpin

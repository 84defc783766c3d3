#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spatialpin {

// Unit icosphere from recursive 4:1 subdivision of the icosahedron. Vertex
// counts by level: 0 → 12, 1 → 42, 2 → 162, 3 → 642 (10·4^level + 2). Faces
// are counter-clockwise seen from outside.
struct Icosphere {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
};

Icosphere MakeIcosphere(int level);

// The vertices of MakeIcosphere(level): uniformly spread view directions.
std::vector<Eigen::Vector3d> IcosphereDirections(int level);

}  // namespace spatialpin

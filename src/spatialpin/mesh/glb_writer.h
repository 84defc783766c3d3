#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// A glTF binary scene to write: named meshes, and root nodes that place them.
// Coordinates are written as given (metres, in whatever frame the caller
// chose; glTF viewers assume y up). Nodes are kept separate from meshes so
// that node animations (keyed by node index) can be added later without
// changing how meshes are stored.
struct GlbScene {
  struct Mesh {
    std::string name;
    TriangleMesh mesh;  // vertex colours written as COLOR_0 when present
  };
  struct Node {
    std::string name;
    int mesh = -1;          // index into meshes
    Sim3 parent_from_node;  // the node's transform (uniform scale)
  };
  // A node's transform keyed over time (glTF animation: one LINEAR sampler
  // each for translation and rotation; viewers slerp the rotations).
  struct Animation {
    std::string name;
    int node = -1;                              // index into nodes
    std::vector<double> times_s;                // strictly increasing, >= 0
    std::vector<Eigen::Vector3d> translations;  // parent_from_node translation at each time
    std::vector<Eigen::Quaterniond> rotations;  // parent_from_node rotation at each time
  };
  std::vector<Mesh> meshes;
  std::vector<Node> nodes;
  std::vector<Animation> animations;

  // Adds a mesh and a root node of the same name showing it; returns the node index.
  int Add(const std::string& name, const TriangleMesh& mesh, const Sim3& parent_from_node = Sim3());
};

// Writes the scene as one .glb (single embedded buffer), atomically. Throws
// spatialpin::Error naming the file for an empty mesh, a node that names no
// mesh, a scene without nodes, or an animation with no keys, keys of
// mismatched counts, times that are not increasing, or an unknown node.
void WriteGlb(const std::filesystem::path& path, const GlbScene& scene);

// The rotation taking our z-up world to glTF's y-up frame: (x, y, z) -> (x, z, -y).
Sim3 GltfFromWorld();

}  // namespace spatialpin

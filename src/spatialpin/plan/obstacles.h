#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "spatialpin/plan/collision.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// One k-means cluster of an object's surface points: its axis-aligned box
// (the paper's "voxel"), before growing by the moving object's size.
struct ObstacleCluster {
  int object = -1;
  Box3 box;
};

struct ObstacleOptions {
  int samples_per_object = 1500;  // area-weighted surface samples (plus the mesh vertices)
  int clusters_per_object = 48;   // "a high number of clusters"
  uint64_t seed = 1;
};

// Clusters the surface of every ok object except `moving_id` (its
// mesh_world; objects without a mesh contribute their OBB's corners and
// surface samples of it). Same seed, same clusters.
std::vector<ObstacleCluster> BuildObstacleClusters(const Scene& scene, int moving_id, const ObstacleOptions& options);

// What collides of an object: its placed mesh, or its OBB as 12 triangles when it has none.
TriangleMesh ObstacleMesh(const SceneObject& o);

// Half extents of the world-axis-aligned box around an oriented box of
// `size` (W, D, H) rotated by world_R_object: |R| size / 2.
Eigen::Vector3d WorldHalfExtents(const Eigen::Matrix3d& world_R_object, const Eigen::Vector3d& size);

// An object's shape relative to its centre, in its own frame: its mesh's
// vertices (ObstacleMesh). Its extents follow the shape, not the OBB: a
// reconstructed sphere's OBB may be turned any way, its mesh's height is
// the same.
std::vector<Eigen::Vector3d> LocalShape(const SceneObject& o);
// The world-axis box, relative to the centre, around `shape` rotated by world_R_object.
Box3 RotatedExtent(const std::vector<Eigen::Vector3d>& shape, const Eigen::Matrix3d& world_R_object);
// The world height of an object's highest and lowest points (of its mesh).
double TopHeight(const SceneObject& o);
double BottomHeight(const SceneObject& o);

// Each cluster's box grown by `half_extents` on every side.
std::vector<Box3> InflateClusters(const std::vector<ObstacleCluster>& clusters, const Eigen::Vector3d& half_extents);
// The configuration-space obstacle of a shape whose extent around its centre
// is `extent`: the cluster box minus the extent (its centre collides exactly
// where its extent box meets the cluster's).
std::vector<Box3> InflateClusters(const std::vector<ObstacleCluster>& clusters, const Box3& extent);

// The support plane's world height when the scene has one, else the lowest
// point of the ok objects' meshes (they rest on something); nullopt for a
// scene without ok objects.
std::optional<double> SupportHeight(const Scene& scene);

}  // namespace spatialpin

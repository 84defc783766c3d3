#include "spatialpin/plan/obstacles.h"

#include <random>

#include <opencv2/core.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Area-weighted points on the mesh's triangles, and its vertices.
std::vector<Eigen::Vector3f> SurfacePoints(const TriangleMesh& mesh, int count, std::mt19937_64& rng) {
  std::vector<Eigen::Vector3f> points = mesh.vertices;
  std::vector<double> cumulative;
  cumulative.reserve(mesh.faces.size());
  double total = 0;
  for (const auto& f : mesh.faces) {
    total += 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
    cumulative.push_back(total);
  }
  if (total <= 0) return points;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const size_t k = std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin();
    const auto& f = mesh.faces[std::min(k, mesh.faces.size() - 1)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    points.push_back(mesh.vertices[f[0]] + static_cast<float>(a) * (mesh.vertices[f[1]] - mesh.vertices[f[0]]) +
                     static_cast<float>(b) * (mesh.vertices[f[2]] - mesh.vertices[f[0]]));
  }
  return points;
}

}  // namespace

TriangleMesh ObstacleMesh(const SceneObject& o) {
  if (!o.mesh_world.empty()) return o.mesh_world;
  TriangleMesh m;
  const Eigen::Vector3d h = o.size_m / 2;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
    m.vertices.push_back((o.world_from_object * local).cast<float>());
  }
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

std::vector<ObstacleCluster> BuildObstacleClusters(const Scene& scene, int moving_id, const ObstacleOptions& options) {
  if (options.samples_per_object < 1 || options.clusters_per_object < 1)
    throw Error("plan: obstacle sampling needs at least one sample and one cluster per object");
  std::mt19937_64 rng(options.seed);
  std::vector<ObstacleCluster> out;
  for (const SceneObject& o : scene.objects) {
    if (!o.ok || o.id == moving_id) continue;
    const std::vector<Eigen::Vector3f> points = SurfacePoints(ObstacleMesh(o), options.samples_per_object, rng);
    if (points.empty()) continue;
    const int k = std::min<int>(options.clusters_per_object, static_cast<int>(points.size()));
    cv::Mat data(static_cast<int>(points.size()), 3, CV_32F);
    for (size_t i = 0; i < points.size(); ++i)
      for (int c = 0; c < 3; ++c) data.at<float>(static_cast<int>(i), c) = points[i][c];
    cv::Mat labels, centers;
    cv::theRNG().state = rng();  // cv::kmeans draws its k-means++ seeds from the thread's RNG
    cv::kmeans(data, k, labels, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-5), 1,
               cv::KMEANS_PP_CENTERS, centers);
    std::vector<Box3> boxes(k);
    for (size_t i = 0; i < points.size(); ++i) boxes[labels.at<int>(static_cast<int>(i))].extend(points[i].cast<double>());
    for (const Box3& b : boxes)
      if (!b.isEmpty()) out.push_back({o.id, b});
  }
  return out;
}

Eigen::Vector3d WorldHalfExtents(const Eigen::Matrix3d& world_R_object, const Eigen::Vector3d& size) {
  return world_R_object.cwiseAbs() * (size / 2);
}

std::vector<Eigen::Vector3d> LocalShape(const SceneObject& o) {
  const Rigid3 object_from_world = o.world_from_object.Inverse();
  std::vector<Eigen::Vector3d> out;
  for (const auto& v : ObstacleMesh(o).vertices) out.push_back(object_from_world * v.cast<double>());
  return out;
}

Box3 RotatedExtent(const std::vector<Eigen::Vector3d>& shape, const Eigen::Matrix3d& world_R_object) {
  Box3 b;
  for (const auto& p : shape) b.extend(world_R_object * p);
  return b;
}

double TopHeight(const SceneObject& o) {
  return o.Center().z() + RotatedExtent(LocalShape(o), o.world_from_object.RotationMatrix()).max().z();
}

double BottomHeight(const SceneObject& o) {
  return o.Center().z() + RotatedExtent(LocalShape(o), o.world_from_object.RotationMatrix()).min().z();
}

std::vector<Box3> InflateClusters(const std::vector<ObstacleCluster>& clusters, const Eigen::Vector3d& half_extents) {
  return InflateClusters(clusters, Box3(-half_extents, half_extents));
}

std::vector<Box3> InflateClusters(const std::vector<ObstacleCluster>& clusters, const Box3& extent) {
  std::vector<Box3> out;
  out.reserve(clusters.size());
  for (const auto& c : clusters) out.emplace_back(c.box.min() - extent.max(), c.box.max() - extent.min());
  return out;
}

std::optional<double> SupportHeight(const Scene& scene) {
  if (scene.support_plane) return scene.support_plane->height_world;
  std::optional<double> lowest;
  for (const SceneObject& o : scene.objects) {
    if (!o.ok) continue;
    const double bottom = BottomHeight(o);
    lowest = lowest ? std::min(*lowest, bottom) : bottom;
  }
  return lowest;
}

}  // namespace spatialpin

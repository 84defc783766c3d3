#include "spatialpin/scene/relations.h"

#include <cmath>

namespace spatialpin {

std::string ToString(Direction d) {
  switch (d) {
    case Direction::kLeft: return "left";
    case Direction::kRight: return "right";
    case Direction::kFront: return "front";
    case Direction::kBack: return "back";
    case Direction::kAbove: return "above";
    case Direction::kBelow: return "below";
    case Direction::kFrontLeft: return "front-left";
    case Direction::kFrontRight: return "front-right";
    case Direction::kBackLeft: return "back-left";
    case Direction::kBackRight: return "back-right";
  }
  return "?";
}

std::optional<Direction> ClassifyDirection(const Eigen::Vector3d& d) {
  const double h = std::hypot(d.x(), d.y());
  if (h == 0 && d.z() == 0) return std::nullopt;
  if (std::abs(d.z()) > h) return d.z() > 0 ? Direction::kAbove : Direction::kBelow;
  // Counter-clockwise from +x in 45-degree steps.
  static constexpr Direction kSectors[8] = {Direction::kRight, Direction::kBackRight, Direction::kBack,
                                            Direction::kBackLeft, Direction::kLeft, Direction::kFrontLeft,
                                            Direction::kFront, Direction::kFrontRight};
  const double deg = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
  const int sector = static_cast<int>(std::floor((deg + 22.5) / 45.0));
  return kSectors[((sector % 8) + 8) % 8];
}

namespace {

struct Box {
  Eigen::Matrix3d axes;  // columns: box axes in world
  Eigen::Vector3d center;
  Eigen::Vector3d half;

  Box(const Rigid3& world_from_box, const Eigen::Vector3d& size)
      : axes(world_from_box.RotationMatrix()), center(world_from_box.translation), half(0.5 * size.cwiseAbs()) {}

  Eigen::Vector3d Project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d local = axes.transpose() * (p - center);
    return center + axes * local.cwiseMax(-half).cwiseMin(half);
  }
  double Radius(const Eigen::Vector3d& unit) const { return (axes.transpose() * unit).cwiseAbs().dot(half); }
};

bool Overlap(const Box& a, const Box& b) {
  const Eigen::Vector3d t = b.center - a.center;
  auto separates = [&](const Eigen::Vector3d& axis) {
    const double n = axis.norm();
    if (n < 1e-9) return false;  // parallel edges: covered by the face axes
    const Eigen::Vector3d u = axis / n;
    return std::abs(t.dot(u)) > a.Radius(u) + b.Radius(u);
  };
  for (int i = 0; i < 3; ++i)
    if (separates(a.axes.col(i)) || separates(b.axes.col(i))) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (separates(a.axes.col(i).cross(b.axes.col(j)))) return false;
  return true;
}

}  // namespace

double BoxSurfaceGap(const Rigid3& world_from_a, const Eigen::Vector3d& size_a, const Rigid3& world_from_b,
                     const Eigen::Vector3d& size_b) {
  const Box a(world_from_a, size_a), b(world_from_b, size_b);
  if (Overlap(a, b)) return 0;
  Eigen::Vector3d p = a.Project(b.center);
  Eigen::Vector3d q = b.Project(p);
  for (int step = 0; step < 1000; ++step) {
    const Eigen::Vector3d p_next = a.Project(q);
    const Eigen::Vector3d q_next = b.Project(p_next);
    const double moved = (p_next - p).norm() + (q_next - q).norm();
    p = p_next;
    q = q_next;
    if (moved < 1e-7) break;
  }
  return (p - q).norm();
}

std::vector<ObjectRelations> ClosestPerDirection(const Scene& scene) {
  std::vector<ObjectRelations> out;
  for (const SceneObject& self : scene.objects) {
    if (!self.ok) continue;
    ObjectRelations rel;
    rel.id = self.id;
    for (const SceneObject& other : scene.objects) {
      if (!other.ok || other.id == self.id) continue;
      const Eigen::Vector3d d = other.Center() - self.Center();
      const std::optional<Direction> dir = ClassifyDirection(d);
      if (!dir) continue;
      std::optional<Neighbour>& slot = rel.closest[static_cast<int>(*dir)];
      const double dist = d.norm();
      if (slot && (slot->center_distance_m < dist || (slot->center_distance_m == dist && slot->id < other.id)))
        continue;
      slot = Neighbour{other.id, dist,
                       BoxSurfaceGap(self.world_from_object, self.size_m, other.world_from_object, other.size_m)};
    }
    out.push_back(rel);
  }
  return out;
}

}  // namespace spatialpin

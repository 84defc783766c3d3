#include "spatialpin/plan/shape_collision.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "spatialpin/geometry/interpolation.h"
#include "spatialpin/plan/obstacles.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

constexpr double kFloorTolerance = 1e-6;  // float mesh vertices resting on the support

// Whether the projections of the triangle and of the box on `axis` are apart.
bool Separated(const Eigen::Vector3d& axis, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               const Eigen::Vector3d& c, const Eigen::Vector3d& half) {
  const double pa = axis.dot(a), pb = axis.dot(b), pc = axis.dot(c);
  const double r = half.dot(axis.cwiseAbs());
  return std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r;
}

}  // namespace

bool TriangleBoxOverlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& half) {
  for (int i = 0; i < 3; ++i)
    if (Separated(Eigen::Vector3d::Unit(i), a, b, c, half)) return false;
  if (Separated((b - a).cross(c - a), a, b, c, half)) return false;
  const Eigen::Vector3d edges[3] = {b - a, c - b, a - c};
  for (const auto& e : edges)
    for (int i = 0; i < 3; ++i)
      if (Separated(Eigen::Vector3d::Unit(i).cross(e), a, b, c, half)) return false;
  return true;
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection 5.1.5: the closest point by Voronoi region.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

ShapeCollision::ShapeCollision(const Scene& scene, int moving_id) {
  const SceneObject* moving = scene.Find(moving_id);
  if (!moving || !moving->ok)
    throw Error(fmt::format("plan: object {} is not a reconstructed object of the scene", moving_id));
  shape_ = LocalShape(*moving);
  obb_half_ = moving->size_m / 2;
  radius_ = obb_half_.norm();
  for (const auto& p : shape_) shape_radius_ = std::max(shape_radius_, p.norm());
  radius_ = std::max(radius_, shape_radius_);
  support_z_ = SupportHeight(scene);
  for (const SceneObject& o : scene.objects) {
    if (!o.ok || o.id == moving_id) continue;
    const TriangleMesh mesh = ObstacleMesh(o);
    for (const auto& f : mesh.faces) {
      std::array<Eigen::Vector3d, 3> t;
      Box3 box;
      for (int k = 0; k < 3; ++k) box.extend(t[k] = mesh.vertices[f[k]].cast<double>());
      triangles_.push_back(t);
      triangle_boxes_.push_back(box);
    }
  }
}

bool ShapeCollision::BoxFree(const Eigen::Vector3d& center, const Eigen::Matrix3d& world_R_box,
                             const Eigen::Vector3d& half) const {
  const Eigen::Vector3d reach = world_R_box.cwiseAbs() * half;
  const Box3 bounds(center - reach, center + reach);
  const Eigen::Matrix3d box_R_world = world_R_box.transpose();
  for (size_t i = 0; i < triangles_.size(); ++i) {
    if (!bounds.intersects(triangle_boxes_[i])) continue;
    const auto& t = triangles_[i];
    if (TriangleBoxOverlap(box_R_world * (t[0] - center), box_R_world * (t[1] - center), box_R_world * (t[2] - center),
                           half))
      return false;
  }
  return true;
}

bool ShapeCollision::BallFree(const Eigen::Vector3d& center, double radius) const {
  const Box3 bounds(center.array() - radius, center.array() + radius);
  for (size_t i = 0; i < triangles_.size(); ++i)
    if (bounds.intersects(triangle_boxes_[i]) &&
        PointTriangleDistance(center, triangles_[i][0], triangles_[i][1], triangles_[i][2]) <= radius)
      return false;
  return true;
}

bool ShapeCollision::PoseFree(const Rigid3& pose, double pad_m, double floor_allowance_m) const {
  const Eigen::Matrix3d R = pose.RotationMatrix();
  const Box3 extent = RotatedExtent(shape_, R);
  if (support_z_ && pose.translation.z() + extent.min().z() < *support_z_ - floor_allowance_m - kFloorTolerance)
    return false;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(pad_m);
  return BoxFree(pose.translation, R, obb_half_ + pad) ||
         BoxFree(pose.translation + extent.center(), Eigen::Matrix3d::Identity(), extent.sizes() / 2 + pad) ||
         BallFree(pose.translation, shape_radius_ + pad_m);
}

bool ShapeCollision::MotionFree(const Rigid3& a, const Rigid3& b) const {
  // A point of the object moves at most |Δc| + r |Δθ| over the motion.
  const double travel = (b.translation - a.translation).norm() + radius_ * AngleBetween(a.rotation, b.rotation);
  const int steps = std::max(1, static_cast<int>(std::ceil(travel / (2 * kPadM))));
  double allowance = 0;
  if (support_z_)
    allowance = std::max(0.0, *support_z_ - (a.translation.z() + RotatedExtent(shape_, a.RotationMatrix()).min().z()));
  for (int i = 0; i <= steps; ++i) {
    const double u = static_cast<double>(i) / steps;
    if (!PoseFree(Rigid3(Slerp(a.rotation, b.rotation, u), a.translation + u * (b.translation - a.translation)), kPadM,
                  allowance))
      return false;
  }
  return true;
}

}  // namespace spatialpin

#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/plan/collision.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// Exact closed triangle–box overlap (separating axes: the box's 3 axes, the
// triangle's normal and the 9 edge × axis cross products), with the box
// centred at the origin of the triangle's coordinates and axis-aligned there.
bool TriangleBoxOverlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& half);

// The distance from p to the closed triangle abc.
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

// The fine collision model the planner checks goals and short motions with,
// against which the inflated-cluster CollisionWorld is conservative: the
// moving object is held by three volumes that each contain it — its OBB, the
// world-axis box around its rotated mesh and the ball around its centre
// through its farthest vertex (tight for a ball, whose boxes are loose) — and
// is free where any of them misses every triangle of the other objects'
// meshes (ObstacleMesh) and its lowest vertex is not below the support.
class ShapeCollision {
 public:
  // Throws spatialpin::Error when `moving_id` is not an ok object.
  ShapeCollision(const Scene& scene, int moving_id);

  // The moving object at `pose`, the volumes grown by `pad_m`, and its lowest
  // point at least (support − floor_allowance_m): resting on the support is free.
  bool PoseFree(const Rigid3& pose, double pad_m = kPadM, double floor_allowance_m = 0) const;
  // The straight motion a → b, translation and rotation (slerp) on one
  // parameter as the trajectory moves: poses sampled so that no point of the
  // object moves more than 2 × kPadM between samples, each checked with the
  // boxes grown by kPadM, so the whole sweep is covered; the lowest point is
  // checked at the samples. A start sunk into the support (a reconstruction
  // a little low) may leave it: the floor allows the start's depth.
  bool MotionFree(const Rigid3& a, const Rigid3& b) const;

  static constexpr double kPadM = 0.001;

 private:
  bool BoxFree(const Eigen::Vector3d& center, const Eigen::Matrix3d& world_R_box, const Eigen::Vector3d& half) const;
  bool BallFree(const Eigen::Vector3d& center, double radius) const;

  std::vector<Eigen::Vector3d> shape_;  // the moving object's vertices around its centre, object frame
  Eigen::Vector3d obb_half_ = Eigen::Vector3d::Zero();
  double radius_ = 0;        // of the shape and the OBB around the centre
  double shape_radius_ = 0;  // of the shape alone
  std::optional<double> support_z_;
  std::vector<std::array<Eigen::Vector3d, 3>> triangles_;
  std::vector<Box3> triangle_boxes_;
};

}  // namespace spatialpin

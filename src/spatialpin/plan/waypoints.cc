#include "spatialpin/plan/waypoints.h"

#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin {
namespace {

constexpr double kParallel = 1e-6;  // |d × u| below this: d and u are parallel

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// The signed angle about unit `a` taking v's part ⊥ a onto w's part ⊥ a.
double AngleAbout(const Eigen::Vector3d& a, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  const Eigen::Vector3d vp = v - a * a.dot(v), wp = w - a * a.dot(w);
  return std::atan2(a.dot(vp.cross(wp)), vp.dot(wp));
}

const SceneObject& Object(const Scene& scene, int id) {
  const SceneObject* o = scene.Find(id);
  if (!o) throw Error(fmt::format("plan: object {} is not in the scene", id));
  return *o;
}

}  // namespace

RelativeAxes RelativeAxesOf(const Eigen::Vector3d& object_center, const SceneObject& target) {
  const Eigen::Vector3d to_target = target.Center() - object_center;
  if (to_target.norm() < 1e-9)
    throw Error(fmt::format("plan: the object is at the centre of target {} ({}): no direction toward it", target.id,
                            target.name));
  RelativeAxes r;
  r.direction = to_target.normalized();
  Eigen::Vector3d pitch = r.direction.cross(target.Axis(2));
  if (pitch.norm() < kParallel) pitch = r.direction.cross(target.Axis(1));
  r.pitch_axis = pitch.normalized();
  r.yaw_axis = r.direction.cross(r.pitch_axis).normalized();
  return r;
}

Eigen::Matrix3d RotateSelf(const Eigen::Matrix3d& world_R_object, int axis, double angle_rad) {
  return Rot(world_R_object.col(axis), angle_rad) * world_R_object;
}

Eigen::Matrix3d RotateWref(const Eigen::Matrix3d& world_R_object, const Eigen::Vector3d& object_center,
                           const SceneObject& target, RelativeAxis axis, FixedRotation fixed, double angle_rad) {
  const RelativeAxes r = RelativeAxesOf(object_center, target);
  const Eigen::Vector3d top = world_R_object.col(2), front = -world_R_object.col(1);
  const Eigen::Vector3d goal = fixed == FixedRotation::kBack ? Eigen::Vector3d(-r.direction) : r.direction;
  switch (axis) {
    case RelativeAxis::kPitch:
      if (fixed != FixedRotation::kNone) return Rot(r.pitch_axis, AngleAbout(r.pitch_axis, top, goal)) * world_R_object;
      return Rot(r.pitch_axis, -angle_rad) * world_R_object;
    case RelativeAxis::kYaw: {
      if (fixed != FixedRotation::kNone) return Rot(r.yaw_axis, AngleAbout(r.yaw_axis, front, goal)) * world_R_object;
      const double turn = r.yaw_axis.dot(front.cross(r.direction));
      return Rot(r.yaw_axis, (turn < 0 ? -1.0 : 1.0) * angle_rad) * world_R_object;
    }
    case RelativeAxis::kRoll:
      if (fixed != FixedRotation::kNone)
        throw Error("plan: rotate_wref roll takes degrees, not fixed_towards / fixed_back");
      return Rot(r.direction, angle_rad) * world_R_object;
  }
  return world_R_object;
}

std::vector<SemanticWaypoint> PlanWaypoints(const MotionPlan& plan, const Scene& scene) {
  const SceneObject& moving = Object(scene, plan.manipulating_object);
  std::vector<SemanticWaypoint> out;
  SemanticWaypoint start;
  start.world_from_object = moving.world_from_object;
  out.push_back(start);
  Eigen::Matrix3d R = moving.world_from_object.RotationMatrix();
  Eigen::Vector3d c = moving.Center();
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& s = plan.steps[i];
    SemanticWaypoint w;
    w.step = static_cast<int>(i);
    w.kind = s.kind;
    switch (s.kind) {
      case ManipulationKind::kRotateSelf:
        R = RotateSelf(R, s.self_axis, s.angle_deg * kDeg);
        w.resample.sign = {0, 0, 1};  // make room by lifting, never by lowering
        break;
      case ManipulationKind::kRotateWref:
        R = RotateWref(R, c, Object(scene, s.target), s.relative_axis, s.fixed, s.angle_deg * kDeg);
        w.resample.sign = {0, 0, 1};
        break;
      case ManipulationKind::kTranslateTarObj: {
        const SceneObject& t = Object(scene, s.target);
        c = t.Center() + t.world_from_object.RotationMatrix() * (s.offset_cm / 100.0);
        // The paper's rules on [dx, dy, dz] in the target's axes.
        w.resample.axes = t.world_from_object.RotationMatrix();
        const Eigen::Vector3d& o = s.offset_cm;
        const bool dz = o.z() != 0;
        if (o.isZero()) {
          w.resample.sampled = {true, true, true};
        } else if (o.x() == 0 && o.y() == 0) {
          w.resample.sampled = {false, false, true};
        } else {
          w.resample.sampled = {true, true, dz};
        }
        if (dz) w.resample.sign[2] = o.z() > 0 ? 1 : -1;
        break;
      }
      case ManipulationKind::kTranslateDirecAxis: {
        const Eigen::Vector3d c1 = s.ref1 == plan.manipulating_object ? c : Object(scene, s.ref1).Center();
        const Eigen::Vector3d c2 = s.ref2 == plan.manipulating_object ? c : Object(scene, s.ref2).Center();
        if ((c2 - c1).norm() < 1e-9)
          throw Error(fmt::format("plan: step {}: references {} and {} are at the same place", i + 1, s.ref1, s.ref2));
        const Eigen::Vector3d e = (c2 - c1).normalized();
        const double sigma = s.ref2 == plan.manipulating_object ? -1.0 : 1.0;
        c += sigma * s.distance_cm / 100.0 * e;
        // Sample along the connecting direction only, further along the move.
        const Eigen::Vector3d along = sigma * e;
        Eigen::Vector3d other = along.unitOrthogonal();
        w.resample.axes << along, other, along.cross(other);
        w.resample.sampled = {true, false, false};
        if (s.distance_cm != 0) w.resample.sign[0] = s.distance_cm > 0 ? 1 : -1;
        break;
      }
    }
    w.world_from_object = Rigid3(R, c);
    R = w.world_from_object.RotationMatrix();  // re-orthonormalised through the quaternion
    out.push_back(w);
  }
  return out;
}

}  // namespace spatialpin

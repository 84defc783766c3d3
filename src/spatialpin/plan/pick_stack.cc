#include "spatialpin/plan/pick_stack.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "spatialpin/plan/obstacles.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

const SceneObject& Ok(const Scene& scene, int id, const char* role) {
  const SceneObject* o = scene.Find(id);
  if (!o || !o->ok) throw Error(fmt::format("stack: {} object {} is not a reconstructed object of the scene", role, id));
  return *o;
}

// Where on the target to put something, seen from above: the area-weighted
// centroid of the mesh's faces turned up by more than 45° (its top face,
// tilted or not, or the cap of a ball; the OBB's top face is no guide for a
// reconstructed ball, whose axes may be turned any way), the centre when it
// has none.
Eigen::Vector3d TopFaceCentre(const SceneObject& o) {
  const TriangleMesh mesh = ObstacleMesh(o);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                          c = mesh.vertices[f[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);  // outward, |n| = 2 × area
    if (n.norm() <= 0 || n.z() < std::cos(M_PI / 4) * n.norm()) continue;
    sum += n.norm() * (a + b + c) / 3;
    area += n.norm();
  }
  return area > 0 ? Eigen::Vector3d(sum / area) : o.Center();
}

SemanticWaypoint At(const Rigid3& pose, int step, ManipulationKind kind) {
  SemanticWaypoint w;
  w.step = step;
  w.kind = kind;
  w.world_from_object = pose;
  w.resample.sign = {0, 0, 1};  // make room upward
  return w;
}

}  // namespace

StackPlan PlanStack(const Scene& scene, int pick, int onto, const StackOptions& options) {
  if (pick == onto) throw Error(fmt::format("stack: --pick and --onto are both object {}", pick));
  const SceneObject& object = Ok(scene, pick, "pick");
  const SceneObject& target = Ok(scene, onto, "onto");
  StackPlan plan;
  plan.pick = pick;
  plan.onto = onto;
  const Rigid3 start = object.world_from_object;
  // The object's lowest point below its centre, from its mesh (not its OBB, which is loose around a ball).
  const double below = start.translation.z() - BottomHeight(object);
  double tallest = -std::numeric_limits<double>::infinity();
  for (const SceneObject& o : scene.objects)
    if (o.ok) tallest = std::max(tallest, TopHeight(o));
  const double carry_z = std::max(start.translation.z(), tallest + below + options.lift_m);
  const double release_z = TopHeight(target) + below + options.drop_height_m;
  const Eigen::Vector3d top = TopFaceCentre(target);
  const Eigen::Vector3d above_target(top.x(), top.y(), carry_z);

  plan.object_waypoints.push_back(At(start, -1, ManipulationKind::kTranslateTarObj));
  Rigid3 lifted = start;
  lifted.translation.z() = carry_z;
  plan.object_waypoints.push_back(At(lifted, 0, ManipulationKind::kTranslateTarObj));
  plan.object_waypoints.push_back(At(Rigid3(start.rotation, above_target), 1, ManipulationKind::kTranslateTarObj));
  Rigid3 release(start.rotation, Eigen::Vector3d(above_target.x(), above_target.y(), release_z));
  SemanticWaypoint lowered = At(release, 2, ManipulationKind::kTranslateTarObj);
  lowered.resample.sampled = {false, false, true};  // the paper's rule for a pure +z offset: only higher (world up)
  plan.object_waypoints.push_back(lowered);

  const double height = TopHeight(object) - BottomHeight(object);
  plan.grasp_offset = Eigen::Vector3d(0, 0, options.grasp_height_fraction * height - below);
  const Eigen::Vector3d grasp = start.translation + plan.grasp_offset;
  const Eigen::Vector3d up(0, 0, options.approach_clearance_m);
  plan.end_effector = {grasp + up, grasp, lifted.translation + plan.grasp_offset, above_target + plan.grasp_offset,
                       release.translation + plan.grasp_offset, release.translation + plan.grasp_offset + up};
  plan.placed = release;
  plan.placed.translation.z() -= options.drop_height_m;
  return plan;
}

StackCheck CheckStack(const Rigid3& placed, const Eigen::Vector3d& size, const Rigid3& target_pose,
                      const Eigen::Vector3d& target_size, double tolerance_m) {
  StackCheck c;
  const Eigen::Matrix3d Rt = target_pose.RotationMatrix();
  // The target's top face: of its local ±axes, the one pointing most up.
  int up = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(Rt.col(i).z()) > std::abs(Rt.col(up).z())) up = i;
  const double top = target_pose.translation.z() + WorldHalfExtents(Rt, target_size).z();
  const double bottom = placed.translation.z() - WorldHalfExtents(placed.RotationMatrix(), size).z();
  c.height_gap_m = bottom - top;
  c.resting_on_top = std::abs(c.height_gap_m) <= tolerance_m;
  // Gravity is vertical: the COM's vertical line must meet the top face (tilted or not).
  const Eigen::Vector3d normal = Rt.col(up) * (Rt(2, up) < 0 ? -1.0 : 1.0);
  const Eigen::Vector3d face_centre = target_pose.translation + normal * target_size[up] / 2;
  const Eigen::Vector3d below_com =
      placed.translation + Eigen::Vector3d::UnitZ() * normal.dot(face_centre - placed.translation) / normal.z();
  const Eigen::Vector3d local = Rt.transpose() * (below_com - target_pose.translation);
  double margin = 1e9;
  for (int i = 0; i < 3; ++i)
    if (i != up) margin = std::min(margin, target_size[i] / 2 - std::abs(local[i]));
  c.com_margin_m = margin;
  c.com_over_top = margin >= 0;
  c.success = c.com_over_top && c.resting_on_top;
  return c;
}

std::vector<TimedPose> EndEffectorTrajectory(const StackPlan& plan, const Trajectory& carried, double speed_m_s) {
  std::vector<TimedPose> out;
  if (carried.samples.empty()) return out;
  const Eigen::Quaterniond down = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));  // gripper z points down
  const double approach_s = (plan.end_effector[0] - plan.end_effector[1]).norm() / speed_m_s;
  out.push_back({0, Rigid3(down, plan.end_effector[0])});
  for (const TimedPose& s : carried.samples)
    out.push_back({approach_s + s.t_s, Rigid3(down, s.world_from_object.translation + plan.grasp_offset)});
  out.push_back({out.back().t_s + approach_s, Rigid3(down, out.back().world_from_object.translation +
                                                              Eigen::Vector3d(0, 0, (plan.end_effector[0] - plan.end_effector[1]).norm()))});
  return out;
}

nlohmann::json StackToJson(const StackPlan& plan, const StackCheck& check, const std::vector<TimedPose>& end_effector,
                           const GraspReply* reasoned) {
  nlohmann::json ee = nlohmann::json::array(), waypoints = nlohmann::json::array();
  for (const auto& p : plan.end_effector) waypoints.push_back(ToJson(p));
  for (const auto& s : end_effector) ee.push_back({{"t_s", s.t_s}, {"position_m", ToJson(s.world_from_object.translation)}});
  nlohmann::json j = {{"schema", "spatialpin-stack/1"},
                      {"pick", plan.pick},
                      {"onto", plan.onto},
                      {"policy", reasoned ? "vlm" : "direct-3d"},
                      {"end_effector_waypoints_m", waypoints},
                      {"end_effector_names", {"approach", "grasp", "lift", "above_target", "release", "retreat"}},
                      {"end_effector_trajectory", ee},
                      {"placed", {{"position_m", ToJson(plan.placed.translation)},
                                  {"quaternion_wxyz", {plan.placed.rotation.w(), plan.placed.rotation.x(),
                                                       plan.placed.rotation.y(), plan.placed.rotation.z()}}}},
                      {"check", {{"success", check.success},
                                 {"com_over_top", check.com_over_top},
                                 {"resting_on_top", check.resting_on_top},
                                 {"height_gap_m", check.height_gap_m},
                                 {"com_margin_m", check.com_margin_m}}}};
  if (reasoned)
    j["grasp_reasoning"] = {{"grip", reasoned->firm ? "firm" : "normal"},
                            {"grasp_height_fraction", reasoned->grasp_height_fraction},
                            {"drop_height_m", reasoned->drop_height_m},
                            {"reasoning", reasoned->reasoning}};
  return j;
}

}  // namespace spatialpin

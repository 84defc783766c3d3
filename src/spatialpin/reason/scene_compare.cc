#include "spatialpin/reason/scene_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "spatialpin/mesh/turn_symmetry.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/units.h"
#include "spatialpin/geometry/heading.h"

namespace spatialpin {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMinBaselineM = 0.05;   // two objects closer than this give no usable direction

double Wrap(double a) { return std::remainder(a, 2 * kPi); }  // into [-pi, pi]


// Yaw between two assigned-axes frames of one object (see ObjectChange).
struct Yaw {
  double yaw = 0, period = kPi / 2;
};
Yaw ObjectYaw(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b, const Eigen::Vector3d& size_a,
              const Eigen::Vector3d& size_b) {
  const double raw = YawOf(r_b * r_a.transpose());
  const bool distinct = DistinctWd(size_a) && DistinctWd(size_b);
  const bool swapped = std::abs(size_b.x() - size_a.y()) + std::abs(size_b.y() - size_a.x()) <
                       std::abs(size_b.x() - size_a.x()) + std::abs(size_b.y() - size_a.y());
  Yaw best{std::numeric_limits<double>::infinity(), distinct ? kPi : kPi / 2};
  for (int k = 0; k < 4; ++k) {
    if (distinct && (k % 2 == 1) != swapped) continue;
    const double candidate = Wrap(raw + k * kPi / 2);
    if (std::abs(candidate) < std::abs(best.yaw)) best.yaw = candidate;
  }
  return best;
}

// Heading of a camera about the vertical: its optical axis projected on the
// ground, or its image-up direction when it looks (nearly) straight down or up.
double Heading(const Eigen::Matrix3d& world_from_camera) {
  Eigen::Vector3d h = world_from_camera.col(2);
  if (h.head<2>().norm() < 0.3) h = -world_from_camera.col(1);
  return std::atan2(-h.x(), h.y());
}

struct Matched {
  const SceneObject* a;
  const SceneObject* b;
};

struct Alignment {
  Rigid3 world_a_from_world_b;
  std::vector<bool> inlier;
  int inliers = 0;
  double residual = std::numeric_limits<double>::infinity();
};

class Aligner {
 public:
  Aligner(const Scene& a, const Scene& b, const std::vector<Matched>& matched, const CompareOptions& options)
      : a_(a), matched_(matched), options_(options) {
    if (a.support_plane && b.support_plane) z_offset_ = a.support_plane->height_world - b.support_plane->height_world;
  }

  std::optional<double> z_offset() const { return z_offset_; }

  // 2D Procrustes on the horizontal centres of `use`, vertical offset from the
  // support planes (or the mean over `use` without them).
  Rigid3 Fit(const std::vector<int>& use) const {
    Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
    for (int k : use) ca += matched_[k].a->Center(), cb += matched_[k].b->Center();
    ca /= use.size();
    cb /= use.size();
    double s_cos = 0, s_sin = 0;
    for (int k : use) {
      const Eigen::Vector3d pa = matched_[k].a->Center() - ca, pb = matched_[k].b->Center() - cb;
      s_cos += pa.x() * pb.x() + pa.y() * pb.y();
      s_sin += pa.y() * pb.x() - pa.x() * pb.y();
    }
    const Eigen::Matrix3d r = RotationAboutZ(std::atan2(s_sin, s_cos));
    Eigen::Vector3d t = ca - r * cb;
    if (z_offset_) t.z() = *z_offset_;
    return Rigid3(r, t);
  }

  Alignment Score(const Rigid3& world_a_from_world_b) const {
    Alignment al;
    al.world_a_from_world_b = world_a_from_world_b;
    al.inlier.assign(matched_.size(), false);
    al.residual = 0;
    const Eigen::Vector3d camera_a = a_.world_from_camera.translation;
    for (size_t k = 0; k < matched_.size(); ++k) {
      const SceneObject &oa = *matched_[k].a, &ob = *matched_[k].b;
      const double position = (world_a_from_world_b * ob.Center() - oa.Center()).norm();
      const double tolerance =
          options_.static_position_m + options_.static_position_rel * (oa.Center() - camera_a).norm();
      bool agrees = position < tolerance && std::abs(ob.tilt_rad - oa.tilt_rad) < options_.static_angle_rad;
      if (agrees && DistinctWd(oa.size_m) && DistinctWd(ob.size_m)) {
        const Eigen::Matrix3d r_b = world_a_from_world_b.RotationMatrix() * ob.world_from_object.RotationMatrix();
        agrees = std::abs(ObjectYaw(oa.world_from_object.RotationMatrix(), r_b, oa.size_m, ob.size_m).yaw) <
                 options_.static_angle_rad;
      }
      if (agrees) {
        al.inlier[k] = true;
        ++al.inliers;
        al.residual += position;
      }
    }
    return al;
  }

  std::optional<Alignment> Solve() const {
    std::optional<Alignment> best;
    const int n = static_cast<int>(matched_.size());
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const Eigen::Vector3d da = matched_[j].a->Center() - matched_[i].a->Center();
        const Eigen::Vector3d db = matched_[j].b->Center() - matched_[i].b->Center();
        if (da.head<2>().norm() < kMinBaselineM || db.head<2>().norm() < kMinBaselineM) continue;
        Alignment al = Score(Fit({i, j}));
        if (al.inliers < 2) continue;
        // Refine on the agreeing objects, then score again with the refined frame.
        std::vector<int> use;
        for (int k = 0; k < n; ++k)
          if (al.inlier[k]) use.push_back(k);
        Alignment refined = Score(Fit(use));
        if (refined.inliers >= al.inliers) al = refined;
        if (!best || al.inliers > best->inliers || (al.inliers == best->inliers && al.residual < best->residual))
          best = al;
      }
    }
    return best;
  }

 private:
  const Scene& a_;
  const std::vector<Matched>& matched_;
  const CompareOptions& options_;
  std::optional<double> z_offset_;
};

nlohmann::json Vec(const Eigen::Vector3d& v) { return ToJson(v); }
nlohmann::json VecCmJson(const Eigen::Vector3d& v) { return ToJson(Eigen::Vector3d(v * 100.0)); }

}  // namespace

const ObjectChange* SceneChange::FindByIdA(int id_a) const {
  for (const auto& o : objects)
    if (o.id_a == id_a) return &o;
  return nullptr;
}

namespace {

// The object axis (column of the rotation) about which the placed mesh is a
// solid of revolution, in both scenes; -1 when none (or a sphere: every one, 3).
int SymmetryAxis(const SceneObject& a, const SceneObject& b) {
  const Eigen::Matrix3d ra = a.world_from_object.RotationMatrix(), rb = b.world_from_object.RotationMatrix();
  int found = -1, count = 0;
  for (int k = 0; k < 3; ++k)
    if (TurnInvisibleAbout(a.mesh_world, a.Center(), ra.col(k)) && TurnInvisibleAbout(b.mesh_world, b.Center(), rb.col(k))) {
      found = k;
      ++count;
    }
  return count == 3 ? 3 : count == 1 ? found : -1;
}

double Azimuth(const Eigen::Vector3d& v) { return std::atan2(v.y(), v.x()); }

// A box fitted to a solid of revolution spins about its axis from one fit to
// the next whatever the object did, so that spin is no measurement: a
// sphere's turn, and that of a solid standing on its axis, cannot be seen
// (yaw 0, not rotated); a leaning or lying one turns as its axis does.
void ApplySymmetry(const SceneObject& a, const SceneObject& b, ObjectChange& c) {
  const int axis = SymmetryAxis(a, b);
  if (axis < 0) return;
  constexpr double kUprightRad = 10 * std::numbers::pi / 180;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis_a = c.axes_a.col(std::min(axis, 2)), axis_b = c.axes_b.col(std::min(axis, 2));
  if (axis == 3 || std::abs(axis_a.dot(up)) > std::cos(kUprightRad) || std::abs(axis_b.dot(up)) > std::cos(kUprightRad)) {
    c.turn_invisible = true;
    c.yaw_rad = c.apparent_yaw_rad = 0;
    return;
  }
  // The axis has no head or tail: of its two directions in B, the nearer one's azimuth change.
  const auto turn = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
    double best = std::numeric_limits<double>::infinity();
    for (const double sign : {1.0, -1.0}) {
      const double d = std::remainder(Azimuth(sign * to) - Azimuth(from), 2 * std::numbers::pi);
      if (std::abs(d) < std::abs(best)) best = d;
    }
    return best;
  };
  c.yaw_rad = turn(axis_a, axis_b);
  c.apparent_yaw_rad = turn(axis_a, b.world_from_object.RotationMatrix().col(axis));
  c.yaw_period_rad = std::numbers::pi;
}

}  // namespace

SceneChange CompareScenes(const Scene& a, const Scene& b, const std::map<int, Eigen::Vector3d>& colors_a,
                          const std::map<int, Eigen::Vector3d>& colors_b, const CompareOptions& options) {
  SceneChange change;
  for (const auto& o : a.objects) change.names_a[o.id] = o.name;
  for (const auto& o : b.objects) change.names_b[o.id] = o.name;
  change.association = AssociateObjects(a, b, colors_a, colors_b, options.association);
  std::vector<Matched> matched;
  for (const auto& m : change.association.matches) matched.push_back({a.Find(m.id_a), b.Find(m.id_b)});

  const Aligner aligner(a, b, matched, options);
  CameraChange& cam = change.camera;
  std::vector<bool> inlier(matched.size(), false);
  if (const auto al = aligner.Solve()) {
    cam.source = "static-objects";
    cam.static_objects = al->inliers;
    cam.world_a_from_world_b = al->world_a_from_world_b;
    inlier = al->inlier;
  } else {
    cam.source = aligner.z_offset() ? "support-plane" : "none";
    cam.world_a_from_world_b = Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, aligner.z_offset().value_or(0)));
  }
  const Rigid3& a_from_b = cam.world_a_from_world_b;
  const Rigid3 world_a_from_camera_b = a_from_b * b.world_from_camera;
  cam.camera_a_from_camera_b = a.world_from_camera.Inverse() * world_a_from_camera_b;
  cam.translation_m = world_a_from_camera_b.translation - a.world_from_camera.translation;
  cam.yaw_rad = Wrap(Heading(world_a_from_camera_b.RotationMatrix()) - Heading(a.world_from_camera.RotationMatrix()));
  cam.pitch_a_rad = PitchOf(a.world_from_camera);
  cam.pitch_b_rad = PitchOf(b.world_from_camera);
  const auto roll = [](const Rigid3& w) { return std::asin(std::clamp(w.RotationMatrix().col(0).z(), -1.0, 1.0)); };
  cam.roll_change_rad = roll(b.world_from_camera) - roll(a.world_from_camera);
  cam.rotation_rad = AngleBetween(a.world_from_camera.rotation, world_a_from_camera_b.rotation);
  cam.moved = cam.translation_m.norm() > options.moved_m || cam.rotation_rad > options.rotated_rad;

  for (size_t k = 0; k < matched.size(); ++k) {
    const SceneObject &oa = *matched[k].a, &ob = *matched[k].b;
    ObjectChange c;
    c.id_a = oa.id;
    c.id_b = ob.id;
    c.name = oa.name;
    c.center_a = oa.Center();
    c.center_b = a_from_b * ob.Center();
    c.translation_m = c.center_b - c.center_a;
    c.apparent_translation_m = ob.Center() - oa.Center();
    const Eigen::Matrix3d r_a = oa.world_from_object.RotationMatrix(), r_b = ob.world_from_object.RotationMatrix();
    const Yaw yaw = ObjectYaw(r_a, a_from_b.RotationMatrix() * r_b, oa.size_m, ob.size_m);
    c.yaw_rad = yaw.yaw;
    c.yaw_period_rad = yaw.period;
    c.apparent_yaw_rad = ObjectYaw(r_a, r_b, oa.size_m, ob.size_m).yaw;
    c.tilt_a_rad = oa.tilt_rad;
    c.tilt_b_rad = ob.tilt_rad;
    c.axes_a = r_a;
    c.axes_b = a_from_b.RotationMatrix() * r_b;
    ApplySymmetry(oa, ob, c);
    c.moved = c.Distance() > options.moved_m;
    c.rotated = std::abs(c.yaw_rad) > options.rotated_rad;
    c.tilt_changed = std::abs(c.TiltChange()) > options.tilted_rad;
    c.static_inlier = inlier[k];
    change.objects.push_back(c);
  }
  for (size_t i = 0; i < matched.size(); ++i)
    for (size_t j = i + 1; j < matched.size(); ++j)
      change.pairs.push_back({matched[i].a->id, matched[j].a->id,
                              (matched[i].a->Center() - matched[j].a->Center()).norm(),
                              (matched[i].b->Center() - matched[j].b->Center()).norm()});
  return change;
}

nlohmann::json SceneChangeToJson(const SceneChange& change) {
  const CameraChange& cam = change.camera;
  nlohmann::json j;
  j["schema"] = "spatialpin-change/1";
  nlohmann::json matches = nlohmann::json::array();
  for (const auto& m : change.association.matches)
    matches.push_back({{"id_a", m.id_a}, {"id_b", m.id_b}, {"by", m.by}, {"cost", m.cost}});
  const auto named = [](const std::vector<int>& ids, const std::map<int, std::string>& names) {
    nlohmann::json list = nlohmann::json::array();
    for (int id : ids) list.push_back({{"id", id}, {"name", names.at(id)}});
    return list;
  };
  j["association"] = {{"matches", matches},
                      {"disappeared", named(change.association.disappeared, change.names_a)},
                      {"appeared", named(change.association.appeared, change.names_b)}};
  j["camera"] = {{"source", cam.source},
                 {"static_objects", cam.static_objects},
                 {"world_a_from_world_b", ToJson(Eigen::MatrixXd(cam.world_a_from_world_b.Matrix()))},
                 {"camera_a_from_camera_b", ToJson(Eigen::MatrixXd(cam.camera_a_from_camera_b.Matrix()))},
                 {"translation_m", Vec(cam.translation_m)},
                 {"translation_cm", VecCmJson(cam.translation_m)},
                 {"distance_m", cam.translation_m.norm()},
                 {"yaw_rad", cam.yaw_rad},
                 {"yaw_deg", cam.yaw_rad * kRadToDeg},
                 {"pitch_a_deg", cam.pitch_a_rad * kRadToDeg},
                 {"pitch_b_deg", cam.pitch_b_rad * kRadToDeg},
                 {"pitch_change_rad", cam.pitch_b_rad - cam.pitch_a_rad},
                 {"pitch_change_deg", (cam.pitch_b_rad - cam.pitch_a_rad) * kRadToDeg},
                 {"roll_change_deg", cam.roll_change_rad * kRadToDeg},
                 {"rotation_rad", cam.rotation_rad},
                 {"rotation_deg", cam.rotation_rad * kRadToDeg},
                 {"moved", cam.moved}};
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : change.objects) {
    objects.push_back({{"id_a", o.id_a},
                       {"id_b", o.id_b},
                       {"name", o.name},
                       {"center_a_m", Vec(o.center_a)},
                       {"center_b_m", Vec(o.center_b)},
                       {"translation_m", Vec(o.translation_m)},
                       {"translation_cm", VecCmJson(o.translation_m)},
                       {"distance_m", o.Distance()},
                       {"apparent_translation_m", Vec(o.apparent_translation_m)},
                       {"yaw_rad", o.yaw_rad},
                       {"yaw_deg", o.yaw_rad * kRadToDeg},
                       {"apparent_yaw_deg", o.apparent_yaw_rad * kRadToDeg},
                       {"yaw_period_deg", o.yaw_period_rad * kRadToDeg},
                       {"direction", o.yaw_rad > 0 ? "counter-clockwise" : "clockwise"},
                       {"tilt_a_deg", o.tilt_a_rad * kRadToDeg},
                       {"tilt_b_deg", o.tilt_b_rad * kRadToDeg},
                       {"tilt_change_rad", o.TiltChange()},
                       {"tilt_change_deg", o.TiltChange() * kRadToDeg},
                       {"moved", o.moved},
                       {"rotated", o.rotated},
                       {"turn_invisible", o.turn_invisible},
                       {"tilt_changed", o.tilt_changed},
                       {"static", o.static_inlier}});
  }
  j["objects"] = objects;
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& p : change.pairs)
    pairs.push_back({{"ids_a", {p.id_a1, p.id_a2}},
                     {"distance_a_m", p.distance_a_m},
                     {"distance_b_m", p.distance_b_m},
                     {"change_m", p.distance_b_m - p.distance_a_m}});
  j["pairs"] = pairs;
  return j;
}

}  // namespace spatialpin

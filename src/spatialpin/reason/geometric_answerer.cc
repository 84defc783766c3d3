#include "spatialpin/reason/geometric_answerer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/scene/relations.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin {
namespace {

constexpr double kLeanSectorRad = std::numbers::pi / 4;  // "toward" = within 45 degrees

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Triangles with a bounding sphere, so most can be skipped by a lower bound.
struct TriangleSet {
  std::vector<std::array<Eigen::Vector3d, 3>> corners;
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> radius;

  explicit TriangleSet(const TriangleMesh& m) {
    for (const auto& f : m.faces) {
      const std::array<Eigen::Vector3d, 3> t = {m.vertices[f[0]].cast<double>(), m.vertices[f[1]].cast<double>(),
                                                m.vertices[f[2]].cast<double>()};
      const Eigen::Vector3d c = (t[0] + t[1] + t[2]) / 3.0;
      corners.push_back(t);
      centre.push_back(c);
      radius.push_back(std::max({(t[0] - c).norm(), (t[1] - c).norm(), (t[2] - c).norm()}));
    }
  }

  double Distance(const Eigen::Vector3d& p, double best) const {
    for (size_t i = 0; i < corners.size(); ++i) {
      if ((p - centre[i]).norm() - radius[i] >= best) continue;
      best = std::min(best, (p - ClosestOnTriangle(p, corners[i][0], corners[i][1], corners[i][2])).norm());
    }
    return best;
  }

  // Parity of a ray's crossings along +x (Möller–Trumbore): inside a closed mesh when odd.
  bool Contains(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d dir = Eigen::Vector3d(1, 1e-4, 2e-4).normalized();  // off-axis: no edge hits on grids
    int crossings = 0;
    for (const auto& t : corners) {
      const Eigen::Vector3d e1 = t[1] - t[0], e2 = t[2] - t[0], h = dir.cross(e2);
      const double det = e1.dot(h);
      if (std::abs(det) < 1e-15) continue;
      const Eigen::Vector3d s = p - t[0];
      const double u = s.dot(h) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d qv = s.cross(e1);
      const double v = dir.dot(qv) / det;
      if (v < 0 || u + v > 1) continue;
      if (e2.dot(qv) / det > 0) ++crossings;
    }
    return crossings % 2 == 1;
  }
};

std::string DegreeText(double rad) { return FormatFixed(rad * kRadToDeg, 1) + "°"; }

// What the answers are computed from, per ok object.
struct Facts {
  const SceneObject* object = nullptr;
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;  // columns: local x, y, z in world
  double volume_m3 = 0;
  bool mesh_volume = false;
  double top_z = 0;
  double tilt = 0;                // local z from world up
  double lean_x = 0, lean_y = 0;  // local z from up in the x–z and y–z planes (positive right, back)

  std::string Name() const { return fmt::format("the {} (object {})", object->name, object->id); }
  double Lean(int axis) const { return axis == 0 ? lean_x : lean_y; }
  // Horizontal direction of the lean; zero for an upright object.
  Eigen::Vector2d LeanDirection() const { return Eigen::Vector2d(axes(0, 2), axes(1, 2)); }
};

Facts MakeFacts(const SceneObject& o) {
  Facts f;
  f.object = &o;
  f.centre = o.Center();
  f.axes = o.world_from_object.RotationMatrix();
  const double mesh_volume = o.mesh_world.empty() ? 0.0 : o.mesh_world.Volume();
  f.mesh_volume = mesh_volume > 0;
  f.volume_m3 = f.mesh_volume ? mesh_volume : o.size_m.prod();
  if (!o.mesh_world.empty()) {
    f.top_z = o.mesh_world.Bounds().second.z();
  } else {
    f.top_z = f.centre.z() + 0.5 * f.axes.row(2).cwiseAbs().dot(o.size_m);
  }
  const Eigen::Vector3d z = f.axes.col(2);
  f.tilt = std::acos(std::clamp(z.z(), -1.0, 1.0));
  f.lean_x = std::atan2(z.x(), z.z());
  f.lean_y = std::atan2(z.y(), z.z());
  return f;
}

const char* DirectionWord(int axis, int toward) {
  if (axis == 0) return toward < 0 ? "the left" : "the right";
  return toward < 0 ? "the front" : "the back";
}
const char* AxisLetter(int axis) { return axis == 0 ? "W" : axis == 1 ? "D" : "H"; }
const char* LeanPlane(int axis) { return axis == 0 ? "left-right (x-z plane)" : "front-back (y-z plane)"; }

// The two phrasings of each pairwise relation: holds, reverse.
std::pair<const char*, const char*> RelationWords(const std::string& family) {
  static const std::map<std::string, std::pair<const char*, const char*>> words = {
      {"left_of", {"to the left of", "to the right of"}}, {"behind", {"behind", "in front of"}},
      {"above", {"above", "below"}},                      {"bigger", {"bigger than", "smaller than"}},
      {"taller", {"taller than", "shorter than"}},        {"wider", {"wider than", "narrower than"}},
      {"deeper", {"deeper than", "shallower than"}},      {"more_tilted", {"more tilted than", "less tilted than"}},
  };
  return words.at(family);
}

class Answerer {
 public:
  Answerer(const Scene& scene, const ParsedQuestion& q) : scene_(scene), q_(q) {
    for (const auto& o : scene.objects)
      if (o.ok) facts_.emplace(o.id, MakeFacts(o));
    if (scene.support_plane) {
      table_z_ = scene.support_plane->height_world;
    } else {
      // No plane: heights from the lowest object bottom.
      for (const auto& [id, f] : facts_) {
        const double bottom = f.object->mesh_world.empty()
                                  ? f.centre.z() - 0.5 * f.axes.row(2).cwiseAbs().dot(f.object->size_m)
                                  : f.object->mesh_world.Bounds().first.z();
        table_z_ = std::min(table_z_.value_or(bottom), bottom);
      }
    }
  }

  Answer Run() {
    const std::string& fam = q_.family;
    Answer a;
    a.template_family = fam;
    a.object_ids = q_.object_ids;
    if (fam == "is_tilted") return IsTilted(a);
    if (fam == "leaning_toward") return LeaningToward(a);
    if (fam == "tilt_axis") return TiltAxis(a);
    if (fam == "closest_to") return ClosestTo(a);
    if (fam == "not_upright") return NotUpright(a);
    if (fam == "count_objects") return CountObjects(a);
    if (q_.form == QuestionForm::kNumber) return Number(a);
    if (q_.form == QuestionForm::kWhich) return Which(a);
    return Compare(a);
  }

 private:
  const Facts& Get(int id) const {
    if (const auto it = facts_.find(id); it != facts_.end()) return it->second;
    const SceneObject* o = scene_.Find(id);
    if (!o) throw Error(fmt::format("object {} is not in the scene", id));
    throw Error(fmt::format("object {} ({}) could not be reconstructed: {}", id, o->name, o->failure_reason));
  }
  const Facts& A() const { return Get(q_.object_ids.at(0)); }
  const Facts& B() const { return Get(q_.object_ids.at(1)); }

  // The key a relation compares (larger = the relation holds for A over B), with its evidence.
  std::pair<double, std::string> Key(const Facts& f) const {
    const std::string& name = f.object->name;
    const std::string& fam = q_.family;
    if (fam == "left_of") return {-f.centre.x(), fmt::format("{} centre x = {}", name, FormatCm(f.centre.x()))};
    if (fam == "behind") return {f.centre.y(), fmt::format("{} centre y (away) = {}", name, FormatCm(f.centre.y()))};
    if (fam == "above") return {f.centre.z(), fmt::format("{} centre z = {}", name, FormatCm(f.centre.z()))};
    if (fam == "bigger")
      return {f.volume_m3, fmt::format("{} volume = {} cm³ ({})", name, FormatFixed(f.volume_m3 * 1e6, 0),
                                       f.mesh_volume ? "mesh" : "box W×D×H")};
    if (fam == "taller")
      return {f.top_z, fmt::format("{} top = {} above the table", name, FormatCm(f.top_z - table_z_.value_or(0)))};
    if (fam == "wider") return {f.object->size_m.x(), fmt::format("{} W = {}", name, FormatCm(f.object->size_m.x()))};
    if (fam == "deeper") return {f.object->size_m.y(), fmt::format("{} D = {}", name, FormatCm(f.object->size_m.y()))};
    // more_tilted: from the vertical, or along one direction.
    if (q_.axis == 2) return {f.tilt, fmt::format("{} tilt = {}", name, DegreeText(f.tilt))};
    const double lean = f.Lean(q_.axis);
    if (q_.toward == 0)
      return {std::abs(lean), fmt::format("{} lean in the {} = {}", name, LeanPlane(q_.axis), DegreeText(lean))};
    return {q_.toward * lean,
            fmt::format("{} lean toward {} = {}", name, DirectionWord(q_.axis, q_.toward), DegreeText(q_.toward * lean))};
  }

  Answer Compare(Answer& a) const {
    const auto [ka, ea] = Key(A());
    const auto [kb, eb] = Key(B());
    const bool yes = (ka > kb) != q_.reverse;
    const auto [holds, reverse] = RelationWords(q_.family);
    a.type = Answer::Type::kYesNo;
    a.yes = yes;
    a.text = fmt::format("{}: {} is {}{} {}.", yes ? "Yes" : "No", A().Name(), yes ? "" : "not ",
                         q_.reverse ? reverse : holds, B().Name());
    a.evidence = ea + "; " + eb;
    return a;
  }

  std::vector<const Facts*> Candidates() const {
    std::vector<const Facts*> out;
    if (!q_.object_ids.empty()) {
      for (int id : q_.object_ids) out.push_back(&Get(id));
    } else {
      for (const auto& o : scene_.objects)
        if (o.ok) out.push_back(&facts_.at(o.id));
    }
    if (out.empty()) throw Error("no reconstructed object in the scene to answer about");
    return out;
  }

  Answer Which(Answer& a) const {
    const Facts* best = nullptr;
    double best_key = -std::numeric_limits<double>::infinity();
    std::string evidence;
    for (const Facts* f : Candidates()) {
      const auto [key, e] = Key(*f);
      const double k = q_.reverse ? -key : key;
      if (!best || k > best_key) best = f, best_key = k;
      evidence += (evidence.empty() ? "" : "; ") + e;
    }
    a.type = Answer::Type::kObject;
    a.object_ids = {best->object->id};
    const auto [holds, reverse] = RelationWords(q_.family);
    a.text = fmt::format("{}{}: it is {} the other{}.", static_cast<char>(std::toupper(best->Name()[0])),
                         best->Name().substr(1), q_.reverse ? reverse : holds,
                         Candidates().size() > 2 ? "s" : "");
    a.evidence = evidence + FailedNote();
    return a;
  }

  Answer ClosestTo(Answer& a) const {
    const Facts& from = A();
    const Facts* best = nullptr;
    double best_d = 0;
    std::string evidence;
    for (const auto& [id, f] : facts_) {
      if (id == from.object->id) continue;
      const double d = (f.centre - from.centre).norm();
      if (!best || (q_.reverse ? d > best_d : d < best_d)) best = &f, best_d = d;
      evidence += fmt::format("{}{}: {}", evidence.empty() ? "" : "; ", f.object->name, FormatCm(d));
    }
    if (!best) throw Error(fmt::format("{} is the only reconstructed object", from.Name()));
    a.type = Answer::Type::kObject;
    a.object_ids = {best->object->id};
    a.text = fmt::format("{}{}, {} from {} (centre to centre).", static_cast<char>(std::toupper(best->Name()[0])),
                         best->Name().substr(1), FormatCm(best_d), from.Name());
    a.evidence = "centre distances from " + from.object->name + ": " + evidence + FailedNote();
    return a;
  }

  // Tilted along the asked direction: tilted, and leaning within 45 degrees of it.
  bool TiltedToward(const Facts& f, int axis, int toward) const {
    if (f.tilt * kRadToDeg <= kTiltedDeg) return false;
    const Eigen::Vector2d dir = f.LeanDirection().normalized();
    const Eigen::Vector2d want = axis == 0 ? Eigen::Vector2d(toward, 0) : Eigen::Vector2d(0, toward);
    return dir.dot(want) >= std::cos(kLeanSectorRad);
  }

  std::string LeanEvidence(const Facts& f) const {
    return fmt::format("{} tilt = {} from the vertical (lean toward the right {}, toward the back {}); tilted means more "
                       "than {}°",
                       f.object->name, DegreeText(f.tilt), DegreeText(f.lean_x), DegreeText(f.lean_y), FormatFixed(kTiltedDeg, 0));
  }

  Answer IsTilted(Answer& a) const {
    const Facts& f = A();
    const bool directional = q_.axis != 2 && q_.toward != 0;
    const bool tilted = directional ? TiltedToward(f, q_.axis, q_.toward) : f.tilt * kRadToDeg > kTiltedDeg;
    const bool yes = tilted != q_.reverse;
    a.type = Answer::Type::kYesNo;
    a.yes = yes;
    if (directional) {
      a.text = fmt::format("{}: {} is {}tilted toward {}.", yes ? "Yes" : "No", f.Name(), tilted ? "" : "not ",
                           DirectionWord(q_.axis, q_.toward));
    } else {
      a.text = fmt::format("{}: {} is {} ({} from the vertical).", yes ? "Yes" : "No", f.Name(),
                           tilted ? "tilted" : "upright", DegreeText(f.tilt));
    }
    a.evidence = LeanEvidence(f);
    return a;
  }

  Answer LeaningToward(Answer& a) const {
    const Facts &fa = A(), &fb = B();
    const Eigen::Vector2d to_b = (fb.centre - fa.centre).head<2>();
    const Eigen::Vector2d lean = fa.LeanDirection();
    const double off = lean.norm() > 0 && to_b.norm() > 0
                           ? std::acos(std::clamp(lean.normalized().dot(to_b.normalized()), -1.0, 1.0))
                           : std::numbers::pi;
    const bool tilted = fa.tilt * kRadToDeg > kTiltedDeg;
    const bool yes = tilted && off <= kLeanSectorRad;
    a.type = Answer::Type::kYesNo;
    a.yes = yes;
    a.text = fmt::format("{}: {} {} {}.", yes ? "Yes" : "No", fa.Name(), yes ? "leans toward" : "does not lean toward",
                         fb.Name());
    a.evidence = LeanEvidence(fa) + fmt::format("; its lean points {} away from the direction to {}", DegreeText(off),
                                                fb.object->name);
    return a;
  }

  Answer TiltAxis(Answer& a) const {
    const Facts& f = A();
    const int axis = std::abs(f.lean_x) >= std::abs(f.lean_y) ? 0 : 1;
    a.type = Answer::Type::kAxis;
    a.axis = AxisLetter(axis);
    a.text = fmt::format("{}: {} leans most in the {} ({}).", a.axis, f.Name(), LeanPlane(axis), DegreeText(f.Lean(axis)));
    a.evidence = LeanEvidence(f);
    return a;
  }

  std::string FailedNote() const {
    std::string note;
    for (const auto& o : scene_.objects)
      if (!o.ok) note += fmt::format("; object {} ({}) not reconstructed, left out", o.id, o.name);
    return note;
  }

  Answer NotUpright(Answer& a) const {
    std::vector<int> ids;
    std::string names, evidence;
    for (const auto& o : scene_.objects) {
      if (!o.ok) continue;
      const Facts& f = facts_.at(o.id);
      evidence += fmt::format("{}{} tilt = {}", evidence.empty() ? "" : "; ", o.name, DegreeText(f.tilt));
      if ((f.tilt * kRadToDeg > kTiltedDeg) == q_.reverse) continue;
      ids.push_back(o.id);
      names += (names.empty() ? "" : ", ") + f.Name();
    }
    const char* what = q_.reverse ? "upright" : "not upright";
    a.object_ids = ids;
    a.evidence = evidence + fmt::format("; tilted means more than {}°", FormatFixed(kTiltedDeg, 0)) + FailedNote();
    if (q_.form == QuestionForm::kCount) {
      a.type = Answer::Type::kCount;
      a.value_si = static_cast<double>(ids.size());
      a.reported_value = a.value_si;
      a.text = fmt::format("{} object{} {} {}{}{}.", ids.size(), ids.size() == 1 ? "" : "s",
                           ids.size() == 1 ? "is" : "are", what, ids.empty() ? "" : ": ", names);
    } else {
      a.type = Answer::Type::kObjects;
      a.text = ids.empty() ? fmt::format("None: no object is {}.", what) : fmt::format("{} ({}).", names, what);
    }
    return a;
  }

  Answer CountObjects(Answer& a) const {
    std::vector<int> ids = q_.object_ids;
    if (ids.empty())
      for (const auto& o : scene_.objects) ids.push_back(o.id);
    std::string names;
    for (int id : ids) names += fmt::format("{}{} (object {})", names.empty() ? "" : ", ", scene_.Find(id)->name, id);
    a.type = Answer::Type::kCount;
    a.object_ids = ids;
    a.value_si = static_cast<double>(ids.size());
    a.reported_value = a.value_si;
    a.text = fmt::format("{}: {}.", ids.size(), names.empty() ? "no objects" : names);
    a.evidence = fmt::format("{} object{} in the scene{}", scene_.objects.size(),
                             scene_.objects.size() == 1 ? "" : "s", FailedNote());
    return a;
  }

  void SetLength(Answer& a, double metres) const {
    const std::string& u = q_.length_unit;
    const int decimals = u == "m" ? 3 : u == "mm" ? 0 : 1;
    const double scale = u == "m" ? 1.0 : u == "mm" ? 1000.0 : kCmPerM;
    a.value_si = metres;
    a.unit_si = "m";
    a.unit = u;
    a.reported_value = std::stod(FormatFixed(metres * scale, decimals));
    a.type = Answer::Type::kNumber;
  }
  void SetAngle(Answer& a, double rad) const {
    const bool in_rad = q_.angle_unit == "rad";
    a.value_si = rad;
    a.unit_si = "rad";
    a.unit = q_.angle_unit;
    a.reported_value = std::stod(FormatFixed(in_rad ? rad : rad * kRadToDeg, in_rad ? 3 : 0));
    a.type = Answer::Type::kNumber;
  }
  std::string Reported(const Answer& a) const {
    const bool degrees = a.unit == "deg";
    const int decimals = a.unit == "m" || a.unit == "rad" ? 3 : a.unit == "mm" || degrees ? 0 : 1;
    return FormatFixed(*a.reported_value, decimals) + (degrees ? "°" : " " + a.unit);
  }

  Answer Number(Answer& a) const {
    const std::string& fam = q_.family;
    if (fam == "width_of" || fam == "depth_of" || fam == "height_of") {
      const Facts& f = A();
      const int i = fam == "width_of" ? 0 : fam == "depth_of" ? 1 : 2;
      SetLength(a, f.object->size_m[i]);
      static const char* adjective[] = {"wide", "deep", "tall"};
      a.text = fmt::format("{} is {} {} ({}, along its local {}).", f.Name(), Reported(a), adjective[i], AxisLetter(i),
                           "xyz"[i]);
      const Eigen::Vector3d& s = f.object->size_m;
      a.evidence = fmt::format("{} size W×D×H = {} × {} × {}", f.object->name, FormatCm(s.x()), FormatCm(s.y()), FormatCm(s.z()));
      return a;
    }
    if (fam == "tilt_angle") {
      const Facts& f = A();
      if (q_.axis == 2) {
        SetAngle(a, f.tilt);
        a.text = fmt::format("{} is tilted {} from the vertical.", f.Name(), Reported(a));
      } else if (q_.toward == 0) {
        SetAngle(a, std::abs(f.Lean(q_.axis)));
        a.text = fmt::format("{} is tilted {} in the {}.", f.Name(), Reported(a), LeanPlane(q_.axis));
      } else {
        SetAngle(a, q_.toward * f.Lean(q_.axis));
        a.text = fmt::format("{} is tilted {} toward {}.", f.Name(), Reported(a), DirectionWord(q_.axis, q_.toward));
      }
      a.evidence = LeanEvidence(f);
      return a;
    }
    const Facts &fa = A(), &fb = B();
    if (fam == "distance") {
      SetLength(a, (fa.centre - fb.centre).norm());
      a.text = fmt::format("{} and {} are {} apart (centre to centre).", fa.Name(), fb.Name(), Reported(a));
      a.evidence = fmt::format("{} centre = [{}, {}, {}] cm; {} centre = [{}, {}, {}] cm", fa.object->name,
                               FormatFixed(kCmPerM * fa.centre.x(), 1), FormatFixed(kCmPerM * fa.centre.y(), 1),
                               FormatFixed(kCmPerM * fa.centre.z(), 1), fb.object->name,
                               FormatFixed(kCmPerM * fb.centre.x(), 1), FormatFixed(kCmPerM * fb.centre.y(), 1),
                               FormatFixed(kCmPerM * fb.centre.z(), 1));
      return a;
    }
    if (fam == "gap") {
      const bool meshes = !fa.object->mesh_world.empty() && !fb.object->mesh_world.empty();
      const double box_gap = BoxSurfaceGap(fa.object->world_from_object, fa.object->size_m,
                                           fb.object->world_from_object, fb.object->size_m);
      SetLength(a, meshes ? MeshSurfaceGap(fa.object->mesh_world, fb.object->mesh_world) : box_gap);
      a.text = fmt::format("The surfaces of {} and {} are {} apart at their closest.", fa.Name(), fb.Name(),
                           Reported(a));
      a.evidence = fmt::format("{}; box-to-box gap {}, centres {} apart",
                               meshes ? "closest points of the placed meshes" : "closest points of the boxes (no meshes)",
                               FormatCm(box_gap), FormatCm((fa.centre - fb.centre).norm()));
      return a;
    }
    if (fam == "angle_between") {
      const int i = q_.axis;
      SetAngle(a, std::acos(std::clamp(fa.axes.col(i).dot(fb.axes.col(i)), -1.0, 1.0)));
      a.text = fmt::format("The {} axes of {} and {} are {} apart.", AxisLetter(i), fa.Name(), fb.Name(), Reported(a));
      const auto axis_text = [&](const Facts& f) {
        const Eigen::Vector3d v = f.axes.col(i);
        return fmt::format("{} {} axis = [{}, {}, {}]", f.object->name, AxisLetter(i), FormatFixed(v.x(), 3),
                           FormatFixed(v.y(), 3), FormatFixed(v.z(), 3));
      };
      a.evidence = axis_text(fa) + "; " + axis_text(fb);
      return a;
    }
    // tilt_difference
    const double ta = q_.axis == 2 ? fa.tilt : fa.Lean(q_.axis), tb = q_.axis == 2 ? fb.tilt : fb.Lean(q_.axis);
    SetAngle(a, std::abs(ta - tb));
    a.text = fmt::format("{} and {} differ by {} in tilt{}.", fa.Name(), fb.Name(), Reported(a),
                         q_.axis == 2 ? " from the vertical" : std::string(" in the ") + LeanPlane(q_.axis));
    a.evidence = LeanEvidence(fa) + "; " + LeanEvidence(fb);
    return a;
  }

  const Scene& scene_;
  const ParsedQuestion& q_;
  std::map<int, Facts> facts_;
  std::optional<double> table_z_;
};

}  // namespace

double MeshSurfaceGap(const TriangleMesh& a, const TriangleMesh& b) {
  if (a.empty() || b.empty()) throw Error("surface gap: an empty mesh");
  const TriangleSet ta(a), tb(b);
  // Interpenetrating meshes: a vertex of one inside the other (only vertices in the other's bounds can be).
  const auto any_inside = [](const TriangleMesh& m, const TriangleMesh& other, const TriangleSet& other_set) {
    const auto [lo, hi] = other.Bounds();
    for (const auto& v : m.vertices) {
      const Eigen::Vector3d p = v.cast<double>();
      if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all() && other_set.Contains(p)) return true;
    }
    return false;
  };
  if (any_inside(a, b, tb) || any_inside(b, a, ta)) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& v : a.vertices) best = tb.Distance(v.cast<double>(), best);
  for (const auto& v : b.vertices) best = ta.Distance(v.cast<double>(), best);
  return best;
}

Answer AnswerParsed(const Scene& scene, const ParsedQuestion& parsed) {
  if (parsed.family.empty()) return NotTemplateAnswer(parsed.why_not);
  return Answerer(scene, parsed).Run();
}

Answer AnswerGeometric(const Scene& scene, const std::string& question) {
  return AnswerParsed(scene, ParseQuestion(question, scene));
}

}  // namespace spatialpin

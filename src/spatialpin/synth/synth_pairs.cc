#include "spatialpin/synth/synth_pairs.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "spatialpin/synth/questions.h"
#include "spatialpin/synth/synth_random.h"
#include "spatialpin/synth/synth_scene.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/geometry/heading.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/parallel.h"
#include "spatialpin/util/units.h"

namespace spatialpin::synth {
namespace fs = std::filesystem;
namespace {

constexpr uint64_t kChangeStream = 0x6368616e6765ull;  // "change"
constexpr uint64_t kPairQuestionStream = 0x69727364ull;  // "irsd"
constexpr int kChangeAttempts = 40;
constexpr double kMinMoveM = 0.08, kMinMoveRel = 0.1;  // a moved object travels at least max(8 cm, 10 % of the distance)
// Margins of the yes/no questions (no question hinges on a few mm or degrees).
constexpr double kDirectionMarginM = 0.03;
constexpr double kDistanceChangeMarginM = 0.03;
constexpr double kTiltChangeMarginDeg = 8.0;
constexpr double kTiltSameBelowDeg = 2.0;


double Signed(SynthRng& rng, double lo, double hi) { return (rng.Chance(0.5) ? 1 : -1) * rng.Uniform(lo, hi); }

bool YawObservable(const SynthObject& o) {
  if (o.shape == Shape::kSphere) return false;
  return !((o.shape == Shape::kCylinder || o.shape == Shape::kCone) && o.placement != Placement::kLying);
}

bool HasUpAxis(const SynthObject& o) { return o.shape != Shape::kSphere && o.placement != Placement::kLying; }

bool AllInView(const SynthScene& s) {
  const Rigid3 camera_from_world = s.world_from_camera.Inverse();
  for (const auto& o : s.objects)
    if (!InsideImage(o.primitive.mesh, camera_from_world * o.world_from_object, s.camera)) return false;
  return true;
}

// No two footprint discs (about the pose origin) overlap.
bool FootprintsClear(const std::vector<SynthObject>& objects) {
  std::vector<std::pair<Eigen::Vector2d, double>> discs;
  for (const auto& o : objects) {
    const Eigen::Matrix3d r = o.world_from_object.RotationMatrix();
    double radius = 0;
    for (const auto& v : o.primitive.mesh.vertices) radius = std::max(radius, (r * v.cast<double>()).head<2>().norm());
    discs.push_back({o.world_from_object.translation.head<2>(), radius});
  }
  for (size_t i = 0; i < discs.size(); ++i)
    for (size_t j = i + 1; j < discs.size(); ++j)
      if ((discs[i].first - discs[j].first).norm() < discs[i].second + discs[j].second + kFootprintGapM) return false;
  return true;
}

// The pose with rotation `r` resting on the table at horizontal position `xy`.
Rigid3 Resting(const SynthObject& o, const Eigen::Matrix3d& r, const Eigen::Vector2d& xy, double table_z) {
  double min_z = INFINITY;
  for (const auto& v : o.primitive.mesh.vertices) min_z = std::min(min_z, (r * v.cast<double>()).z());
  return Rigid3(r, Eigen::Vector3d(xy.x(), xy.y(), table_z - min_z));
}

bool AllVisible(const GeneratedScene& g, const SynthOptions& options) {
  const int min_px = std::max(20, static_cast<int>(2e-4 * options.width * options.height));
  return std::all_of(g.truth.begin(), g.truth.end(), [&](const ObjectTruth& t) {
    return t.visible_px >= min_px && t.visible_fraction >= kMinVisibleFraction;
  });
}

// One draw of the changes; nullopt when b would hide or overlap something.
std::optional<GeneratedPair> DrawChange(const GeneratedScene& a, SynthRng& rng, const SynthOptions& options) {
  const SynthScene& sa = a.scene;
  const int n = static_cast<int>(sa.objects.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Int(0, i)]);
  const int changed = rng.Int(1, std::max(1, (n - 1) / 2));
  std::vector<SynthObject> moved_a = sa.objects;  // b's objects, still in world A
  std::vector<bool> chosen(n, false);
  std::vector<Eigen::Matrix3d> r_change(n, Eigen::Matrix3d::Identity());
  const double view = sa.distance_m * std::tan(sa.fov_v_rad / 2);
  const Eigen::Vector2d center = sa.scene_center_xy;
  for (int c = 0; c < changed; ++c) {
    const int k = order[c];
    SynthObject& o = moved_a[k];
    chosen[k] = true;
    // Clearly beyond what a static object's reconstruction may wander (CompareOptions' tolerance).
    const double step = std::max({kMinMoveM, kMinMoveRel * sa.distance_m, rng.Uniform(0.2, 0.45) * view});
    const double heading = rng.Uniform(0, 2 * std::numbers::pi);
    const Eigen::Vector2d xy = o.world_from_object.translation.head<2>() + step * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    if ((xy - center).norm() > 2 * sa.distance_m) return std::nullopt;
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    if (YawObservable(o) && rng.Chance(0.6)) r = RotationAboutZ(Signed(rng, 15, 40) * kDeg);
    if (o.placement == Placement::kUpright && o.shape != Shape::kSphere && rng.Chance(0.35)) {
      const double phi = rng.Uniform(-std::numbers::pi, std::numbers::pi);
      o.lean_rad = rng.Uniform(12, 25) * kDeg;
      o.placement = Placement::kTilted;  // b's description says so
      r = Eigen::AngleAxisd(o.lean_rad, Eigen::Vector3d(std::cos(phi), std::sin(phi), 0)).toRotationMatrix() * r;
    }
    r_change[k] = r;
    o.world_from_object = Resting(o, r * o.world_from_object.RotationMatrix(), xy, sa.table_z);
  }
  if (!FootprintsClear(moved_a)) return std::nullopt;

  // The camera orbits the scene centre on the table, changes its distance and
  // height a little, and looks up or down by a few degrees more.
  const double psi = Signed(rng, 5, 15) * kDeg;
  const double radial = rng.Uniform(0.9, 1.1), height = rng.Uniform(0.9, 1.1);
  const double pitch_b = std::clamp(sa.pitch_rad + Signed(rng, 2, 6) * kDeg, 0.0, 88 * kDeg);
  const Eigen::Vector3d c3(center.x(), center.y(), sa.table_z);
  Eigen::Vector3d from_center = -c3;
  from_center.head<2>() *= radial;
  from_center.z() *= height;
  GeneratedPair pair;
  pair.world_a_from_world_b = Rigid3(RotationAboutZ(psi), c3 + RotationAboutZ(psi) * from_center);
  const Rigid3 world_b_from_world_a = pair.world_a_from_world_b.Inverse();

  SynthScene sb = sa;
  sb.pitch_rad = pitch_b;
  sb.world_from_camera = WorldFromCameraForUp(Eigen::Vector3d(0, -std::cos(pitch_b), -std::sin(pitch_b)));
  sb.table_z = sa.table_z - pair.world_a_from_world_b.translation.z();
  sb.scene_center_xy = (world_b_from_world_a * c3).head<2>();
  sb.distance_m = (c3 - pair.world_a_from_world_b.translation).norm();
  for (int k = 0; k < n; ++k) sb.objects[k].world_from_object = world_b_from_world_a * moved_a[k].world_from_object;
  if (!AllInView(sb)) return std::nullopt;
  pair.b.scene = std::move(sb);
  pair.b.exact = RenderScene(pair.b.scene);
  pair.b.truth = ComputeTruth(pair.b.scene, pair.b.exact);
  if (!AllVisible(pair.b, options)) return std::nullopt;

  for (int k = 0; k < n; ++k) {
    const ObjectTruth &ta = a.truth[k], &tb = pair.b.truth[k];
    ObjectMotion m;
    m.id = sa.objects[k].id;
    m.moved = chosen[k];
    m.translation_m = chosen[k] ? Eigen::Vector3d(pair.world_a_from_world_b * tb.center_world - ta.center_world)
                                : Eigen::Vector3d::Zero();
    m.yaw_rad = YawOf(r_change[k]);
    m.yaw_observable = YawObservable(sa.objects[k]);
    m.yaw_period_rad = YawPeriod(ta.size_m);
    m.tilt_a_rad = ta.tilt_rad;
    m.tilt_b_rad = tb.tilt_rad;
    pair.motions.push_back(m);
  }
  return pair;
}

nlohmann::json Matrix(const Rigid3& t) { return ToJson(Eigen::MatrixXd(t.Matrix())); }

struct CameraTruth {
  Rigid3 camera_a_from_camera_b;
  Eigen::Vector3d translation_m;
  double yaw_rad, pitch_a_rad, pitch_b_rad, rotation_rad;
};

CameraTruth Camera(const GeneratedPair& p) {
  const Rigid3 world_a_from_camera_b = p.world_a_from_world_b * p.b.scene.world_from_camera;
  return {p.a.scene.world_from_camera.Inverse() * world_a_from_camera_b,
          world_a_from_camera_b.translation - p.a.scene.world_from_camera.translation,
          YawOf(p.world_a_from_world_b.RotationMatrix()),
          p.a.scene.pitch_rad,
          p.b.scene.pitch_rad,
          AngleBetween(p.a.scene.world_from_camera.rotation, world_a_from_camera_b.rotation)};
}

}  // namespace

GeneratedPair GeneratePair(uint64_t seed, int index, const SynthOptions& options) {
  SynthOptions o = options;
  o.min_objects = std::max(3, o.min_objects);
  if (o.max_objects < o.min_objects)
    throw Error(fmt::format("synth --pairs: --max-objects {} is below 3: a pair needs at least 3 objects so that the "
                            "unchanged ones are a majority",
                            options.max_objects));
  GeneratedScene a = GenerateScene(seed, index, o);
  const std::string name = fmt::format("pair_{:04d}", index);
  a.scene.name = name + "/a";
  SynthRng rng(MixSeed(seed, static_cast<uint64_t>(index), kChangeStream));
  for (int attempt = 0; attempt < kChangeAttempts; ++attempt) {
    auto pair = DrawChange(a, rng, o);
    if (!pair) continue;
    pair->name = name;
    pair->b.scene.name = name + "/b";
    pair->a = std::move(a);
    return std::move(*pair);
  }
  throw Error(fmt::format("synth --pairs: pair {} (seed {}): no change of {} tries keeps every object in view and "
                          "apart; try a larger image",
                          index, seed, kChangeAttempts));
}

nlohmann::json ChangesJson(const GeneratedPair& p) {
  const CameraTruth cam = Camera(p);
  nlohmann::json objects = nlohmann::json::array();
  for (size_t k = 0; k < p.motions.size(); ++k) {
    const ObjectMotion& m = p.motions[k];
    objects.push_back({{"id", m.id},
                       {"name", p.a.scene.objects[k].name},
                       {"moved", m.moved},
                       {"translation_m", ToJson(m.translation_m)},
                       {"distance_m", m.translation_m.norm()},
                       {"yaw_deg", m.yaw_rad * kRadToDeg},
                       {"yaw_observable", m.yaw_observable},
                       {"yaw_period_deg", m.yaw_period_rad * kRadToDeg},
                       {"tilt_a_deg", m.tilt_a_rad * kRadToDeg},
                       {"tilt_b_deg", m.tilt_b_rad * kRadToDeg},
                       {"tilt_change_deg", (m.tilt_b_rad - m.tilt_a_rad) * kRadToDeg}});
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (size_t i = 0; i < p.a.truth.size(); ++i)
    for (size_t j = i + 1; j < p.a.truth.size(); ++j)
      pairs.push_back({{"ids", {p.a.truth[i].id, p.a.truth[j].id}},
                       {"distance_a_m", (p.a.truth[i].center_world - p.a.truth[j].center_world).norm()},
                       {"distance_b_m", (p.b.truth[i].center_world - p.b.truth[j].center_world).norm()}});
  return {{"schema", kChangesSchema},
          {"pair", p.name},
          {"frames", {p.a.scene.name, p.b.scene.name}},
          {"world_a_from_world_b", Matrix(p.world_a_from_world_b)},
          {"camera",
           {{"camera_a_from_camera_b", Matrix(cam.camera_a_from_camera_b)},
            {"translation_m", ToJson(cam.translation_m)},
            {"distance_m", cam.translation_m.norm()},
            {"yaw_deg", cam.yaw_rad * kRadToDeg},
            {"pitch_a_deg", cam.pitch_a_rad * kRadToDeg},
            {"pitch_b_deg", cam.pitch_b_rad * kRadToDeg},
            {"pitch_change_deg", (cam.pitch_b_rad - cam.pitch_a_rad) * kRadToDeg},
            {"rotation_deg", cam.rotation_rad * kRadToDeg}}},
          {"objects", objects},
          {"pairs", pairs}};
}

std::vector<nlohmann::json> GeneratePairQuestions(const GeneratedPair& p, uint64_t seed) {
  SynthRng rng(seed);
  std::vector<nlohmann::json> out;
  const auto name = [&](size_t k) { return "the " + p.a.scene.objects[k].name; };
  const auto add = [&](const char* family, bool quantitative, const std::string& text, std::vector<int> ids,
                       nlohmann::json answer) {
    out.push_back({{"id", fmt::format("{}/{}", p.name, out.size())},
                   {"frames", {p.a.scene.name, p.b.scene.name}},
                   {"category", "IrSD"},
                   {"kind", quantitative ? "quantitative" : "qualitative"},
                   {"template", family},
                   {"question", text},
                   {"objects", ids},
                   {"answer", std::move(answer)}});
  };
  const auto yes_no = [](bool v) { return nlohmann::json{{"type", "yes_no"}, {"value", v}}; };
  const auto number = [](double v, const char* unit) {
    return nlohmann::json{{"type", "number"}, {"value", v}, {"unit", unit}};
  };
  const auto pick = [&](std::initializer_list<const char*> phrasings) {
    return std::vector<const char*>(phrasings)[rng.Int(0, static_cast<int>(phrasings.size()) - 1)];
  };
  const auto say = [](const char* phrasing, const std::string& a, const std::string& b = "") {
    return fmt::format(fmt::runtime(phrasing), fmt::arg("A", a), fmt::arg("B", b));
  };
  for (size_t k = 0; k < p.motions.size(); ++k) {
    const ObjectMotion& m = p.motions[k];
    const std::vector<int> ids = {m.id};
    add("moved", false,
        say(pick({"Did {A} move?", "Has {A} been moved?", "Was {A} moved between the two images?", "Does {A} move?"}),
            name(k)),
        ids, yes_no(m.moved));
    if (m.moved) {
      add("moved_distance", true,
          say(pick({"How far did {A} move?", "By how much did {A} move?", "What distance did {A} move?",
                    "What is the total distance {A} moves from its original position?",
                    "What is the actual move distance of {A} when accounting for the camera shot angle change?"}),
              name(k)),
          ids, number(m.translation_m.norm(), "m"));
      add("moved_horizontally", true, say("How far does {A} move horizontally?", name(k)), ids,
          number(m.translation_m.head<2>().norm(), "m"));
      if (std::abs(m.translation_m.z()) > kDirectionMarginM)
        add("moved_vertically", true,
            say(pick({"How far does {A} move vertically?",
                      "What is the change in height of {A} from the first to the second image?"}),
                name(k)),
            ids, number(std::abs(m.translation_m.z()), "m"));
      const Eigen::Vector2d xy = m.translation_m.head<2>();
      const int major = std::abs(xy.x()) >= std::abs(xy.y()) ? 0 : 1;
      const double major_m = xy(major), minor_m = xy(1 - major);
      static const char* const kSides[2][2] = {{"left", "right"}, {"front", "back"}};
      static const char* const kDirectionTruth[2][2] = {{"left", "right"}, {"front", "behind"}};
      if (std::abs(major_m) > kDirectionMarginM) {
        add("moved_along", true,
            fmt::format("How far does {} move towards the {}?", name(k), kSides[major][major_m > 0]), ids,
            number(std::abs(major_m), "m"));
        if (std::abs(major_m) > 1.5 * std::abs(minor_m))
          add("moved_direction", false, say("Along which direction does {A} move?", name(k)), ids,
              {{"type", "direction"}, {"value", kDirectionTruth[major][major_m > 0]}});
      }
      // One direction question on the larger horizontal component, the asked
      // side drawn at random so that yes and no are balanced.
      const Eigen::Vector3d& t = m.translation_m;
      const bool along_x = std::abs(t.x()) >= std::abs(t.y());
      const double along = along_x ? t.x() : t.y();
      if (std::abs(along) > kDirectionMarginM) {
        const bool positive = rng.Chance(0.5);
        const char* family = along_x ? (positive ? "moved_right" : "moved_left") : (positive ? "moved_farther" : "moved_closer");
        const char* text = along_x ? (positive ? "Did {A} move to the right?" : "Did {A} move to the left?")
                                   : (positive ? "Did {A} move farther away from the camera?"
                                               : "Did {A} move closer to the camera?");
        add(family, false, say(text, name(k)), ids, yes_no((along > 0) == positive));
      }
    }
    if (m.yaw_observable) {
      const bool rotated = std::abs(m.yaw_rad) > 10 * kDeg;
      if (rotated || std::abs(m.yaw_rad) < 1 * kDeg)
        add("rotated", false, say(pick({"Did {A} rotate?", "Was {A} turned?", "Has {A} been rotated about the vertical?"}), name(k)),
            ids, yes_no(rotated));
      if (rotated) {
        add("rotation_angle", true,
            say(pick({"By how many degrees did {A} rotate?", "How much did {A} turn about the vertical?",
                      "How many degrees does {A} rotate horizontally?"}),
                name(k)),
            ids, number(std::abs(m.yaw_rad) * kRadToDeg, "deg"));
        add(m.yaw_rad < 0 ? "rotation_clockwise_angle" : "rotation_counter_clockwise_angle", true,
            say(m.yaw_rad < 0 ? "How many degrees does {A} rotate clockwise?"
                              : "How many degrees does {A} rotate counterclockwise?",
                name(k)),
            ids, number(std::abs(m.yaw_rad) * kRadToDeg, "deg"));
        if (std::abs(m.tilt_b_rad - m.tilt_a_rad) * kRadToDeg < kTiltSameBelowDeg)
          add("rotation_own_axis", true, say("Measure the rotation angle of {A} about its own axis.", name(k)), ids,
              number(std::abs(m.yaw_rad) * kRadToDeg, "deg"));
        const bool ask_clockwise = rng.Chance(0.5);
        add(ask_clockwise ? "rotated_clockwise" : "rotated_counter_clockwise", false,
            say(ask_clockwise ? "Seen from above, did {A} rotate clockwise?"
                              : "Seen from above, did {A} rotate counter-clockwise?",
                name(k)),
            ids, yes_no((m.yaw_rad < 0) == ask_clockwise));
      }
    }
    const SynthObject& o = p.a.scene.objects[k];
    if (HasUpAxis(o)) {
      const double dtilt = (m.tilt_b_rad - m.tilt_a_rad) * kRadToDeg;
      if (dtilt > kTiltChangeMarginDeg || std::abs(dtilt) < kTiltSameBelowDeg)
        add("more_tilted", false, say(pick({"Is {A} more tilted than before?", "Did {A} tilt more?", "Is {A} leaning more now?"}), name(k)),
            ids, yes_no(dtilt > kTiltChangeMarginDeg));
      if (std::abs(dtilt) > kTiltChangeMarginDeg || std::abs(dtilt) < kTiltSameBelowDeg) {
        add("inclined", false, say("Does {A} incline?", name(k)), ids, yes_no(std::abs(dtilt) > kTiltChangeMarginDeg));
        add("more_upright", false, say("Does {A} become more upright?", name(k)), ids,
            yes_no(dtilt < -kTiltChangeMarginDeg));
      }
      if (std::abs(dtilt) > kTiltChangeMarginDeg)
        add("tilt_change", true,
            say(pick({"By how many degrees did the tilt of {A} change?", "Measure the tilt of {A} relative to the first image.",
                      "Calculate the difference in the inclination angle of {A} between the two images.",
                      "Determine the change in angle of {A} relative to the ground plane."}),
                name(k)),
            ids, number(std::abs(dtilt), "deg"));
      if (m.tilt_a_rad * kRadToDeg > kTiltChangeMarginDeg)
        add("inclination_first", true, say("What is the inclination angle of {A} in the first image?", name(k)), ids,
            number(m.tilt_a_rad * kRadToDeg, "deg"));
      if (m.tilt_b_rad * kRadToDeg > kTiltChangeMarginDeg)
        add("inclination_second", true, say("Calculate the angle of inclination of {A} in the second image.", name(k)),
            ids, number(m.tilt_b_rad * kRadToDeg, "deg"));
      // Leans along a world direction and turns about the object's own W and
      // D axes, from the axes of both frames in world A.
      const Eigen::Matrix3d& axes_a = p.a.truth[k].axes_world;
      const Eigen::Matrix3d axes_b = p.world_a_from_world_b.RotationMatrix() * p.b.truth[k].axes_world;
      const double lean_back = (LeanAlong(axes_b.col(2), 1) - LeanAlong(axes_a.col(2), 1)) * kRadToDeg;
      if (std::abs(lean_back) > kTiltChangeMarginDeg || std::abs(lean_back) < kTiltSameBelowDeg)
        add("inclined_back", false, say("Does {A} incline more to the back?", name(k)), ids,
            yes_no(lean_back > kTiltChangeMarginDeg));
      const double lean_right = (LeanAlong(axes_b.col(2), 0) - LeanAlong(axes_a.col(2), 0)) * kRadToDeg;
      if (std::abs(lean_right) > kTiltChangeMarginDeg)
        add("lean_change", true,
            fmt::format("How much does {} incline towards the {} compared to the first image?", name(k),
                        lean_right > 0 ? "right" : "left"),
            ids, number(std::abs(lean_right), "deg"));
      const double turn_w = TurnAboutOwnAxis(axes_a, axes_b, 0) * kRadToDeg;
      const double turn_d = TurnAboutOwnAxis(axes_a, axes_b, 1) * kRadToDeg;
      if (std::max(turn_w, turn_d) > kTiltChangeMarginDeg)
        add("rotation_own_wd", true,
            fmt::format("How many degrees does {} rotate about its own {} axis?", name(k), turn_w > turn_d ? "W" : "D"),
            ids, number(std::max(turn_w, turn_d), "deg"));
    }
  }
  for (size_t i = 0; i < p.a.truth.size(); ++i) {
    for (size_t j = i + 1; j < p.a.truth.size(); ++j) {
      const double da = (p.a.truth[i].center_world - p.a.truth[j].center_world).norm();
      const double db = (p.b.truth[i].center_world - p.b.truth[j].center_world).norm();
      if (std::abs(db - da) <= kDistanceChangeMarginM) continue;
      const bool ask_increase = rng.Chance(0.5);
      add(ask_increase ? "distance_increased" : "distance_decreased", false,
          say(ask_increase ? "Did the distance between {A} and {B} increase?"
                           : "Did the distance between {A} and {B} decrease?",
              name(i), name(j)),
          {p.a.truth[i].id, p.a.truth[j].id}, yes_no((db > da) == ask_increase));
      const std::vector<int> ij = {p.a.truth[i].id, p.a.truth[j].id};
      add("distance_change", true, say("How much does the distance between {A} and {B} change?", name(i), name(j)), ij,
          number(std::abs(db - da), "m"));
      add("closer_to", false, say("Does {A} move closer to {B}?", name(i), name(j)), ij, yes_no(db < da));
    }
  }
  for (size_t i = 0; i < p.a.truth.size(); ++i) {
    for (size_t j = i + 1; j < p.a.truth.size(); ++j) {
      const std::vector<int> ij = {p.a.truth[i].id, p.a.truth[j].id};
      add("new_distance", true,
          say("What is the new distance between {A} and {B} in the second image?", name(i), name(j)), ij,
          number((p.b.truth[i].center_world - p.b.truth[j].center_world).norm(), "m"));
      const Eigen::Vector3d relative = p.motions[i].translation_m - p.motions[j].translation_m;
      if (relative.norm() > kDistanceChangeMarginM)
        add("relative_motion", true, say("What is the relative movement of {A} with respect to {B}?", name(i), name(j)),
            ij, number(relative.norm(), "m"));
      if (!HasUpAxis(p.a.scene.objects[i]) || !HasUpAxis(p.a.scene.objects[j])) continue;
      const auto angle = [](const ObjectTruth& x, const ObjectTruth& y) {
        return std::acos(std::clamp(x.axes_world.col(2).dot(y.axes_world.col(2)), -1.0, 1.0)) * kRadToDeg;
      };
      const double change = angle(p.b.truth[i], p.b.truth[j]) - angle(p.a.truth[i], p.a.truth[j]);
      if (std::abs(change) <= kTiltChangeMarginDeg) continue;
      const bool ask_smaller = rng.Chance(0.5);
      add(ask_smaller ? "angle_between_smaller" : "angle_between_larger", false,
          say(ask_smaller ? "Does the angle between {A} and {B} become smaller?"
                          : "Does the angle between {A} and {B} become larger?",
              name(i), name(j)),
          ij, yes_no((change < 0) == ask_smaller));
      add("angle_between_change", true, say("How much does the angle between {A} and {B} change?", name(i), name(j)),
          ij, number(std::abs(change), "deg"));
    }
  }
  std::vector<std::pair<double, int>> moved;
  for (const auto& m : p.motions) moved.push_back({m.translation_m.norm(), m.id});
  std::sort(moved.rbegin(), moved.rend());
  if (moved.size() >= 2 && moved[0].first - moved[1].first > kDistanceChangeMarginM)
    add("moved_most", false, pick({"Which object moved the most?", "Which object was moved the farthest?"}), {moved[0].second},
        {{"type", "object"}, {"value", moved[0].second}});
  std::vector<int> moved_ids;
  int rotated = 0;
  bool rotations_clear = true;
  for (const auto& m : p.motions) {
    if (m.moved) moved_ids.push_back(m.id);
    const double yaw_deg = std::abs(m.yaw_rad) * kRadToDeg;
    rotated += yaw_deg > 10;
    rotations_clear = rotations_clear && (yaw_deg > 10 || yaw_deg < 1);
  }
  add("count_moved", false, pick({"How many objects move?", "How many object(s) move?"}), {},
      {{"type", "count"}, {"value", moved_ids.size()}});
  add("which_moved", false, pick({"Which objects move?", "Which object(s) move?"}), moved_ids,
      {{"type", "objects"}, {"value", moved_ids}});
  if (rotations_clear)
    add("count_rotated", false, pick({"How many objects rotate?", "How many object(s) rotate?"}), {},
        {{"type", "count"}, {"value", rotated}});
  const CameraTruth cam = Camera(p);
  add("camera_moved", false, pick({"Did the camera move?", "Did the camera's viewpoint change?"}), {}, yes_no(true));
  add("camera_distance", true, pick({"How far did the camera move?", "By how much did the camera move?"}), {},
      number(cam.translation_m.norm(), "m"));
  add("camera_yaw", true, pick({"By how many degrees did the camera turn about the vertical?", "How much did the camera rotate left or right?"}),
      {}, number(std::abs(cam.yaw_rad) * kRadToDeg, "deg"));
  add("camera_shot_angle", true,
      pick({"How much did the camera's shot angle change?", "By how many degrees did the camera's pitch change?",
            "By how many degrees has the camera shot angle changed?"}),
      {}, number(std::abs(cam.pitch_b_rad - cam.pitch_a_rad) * kRadToDeg, "deg"));
  if (std::abs(cam.pitch_b_rad - cam.pitch_a_rad) * kRadToDeg > 4)
    add("camera_shot_angle_changed", false, "Does the camera shot angle change?", {}, yes_no(true));
  return out;
}

nlohmann::json WriteSynthPairs(const fs::path& out_dir, int pairs, uint64_t seed, const SynthOptions& options,
                               bool force, int threads) {
  options.Validate();
  if (pairs < 1 || pairs > 10000) throw Error(fmt::format("synth --pairs: --scenes {} must be within 1..10000", pairs));
  PrepareSynthOutput(out_dir, force, "pair");
  nlohmann::json index = {{"schema", kIndexSchema},
                          {"kind", "pairs"},
                          {"seed", seed},
                          {"options", SynthOptionsJson(options)},
                          {"planned_scenes", pairs},
                          {"complete", false},
                          {"scenes", nlohmann::json::array()}};
  WriteFileAtomic(out_dir / "index.json", index.dump(2) + "\n");  // first, so an interrupted run is still ours
  std::vector<nlohmann::json> entries(pairs);
  ParallelFor(pairs, threads, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const GeneratedPair p = GeneratePair(seed, i, options);
      const fs::path dir = out_dir / p.name;
      const nlohmann::json a = WriteGeneratedFrame(p.a, dir / "a", options, seed);
      const nlohmann::json b = WriteGeneratedFrame(p.b, dir / "b", options, seed);
      WriteFileAtomic(dir / "changes.json", ChangesJson(p).dump(2) + "\n");
      const auto questions = GeneratePairQuestions(p, MixSeed(seed, static_cast<uint64_t>(i), kPairQuestionStream));
      std::string lines;
      for (const auto& q : questions) lines += q.dump() + "\n";
      WriteFileAtomic(dir / "questions.jsonl", lines);
      int moved = 0;
      for (const auto& m : p.motions) moved += m.moved;
      entries[i] = {{"name", p.name}, {"objects", p.motions.size()}, {"moved", moved},
                    {"questions", questions.size()}, {"shot", a["shot"]}, {"frames", {a["name"], b["name"]}}};
    }
  });
  index["scenes"] = entries;
  index["complete"] = true;
  WriteFileAtomic(out_dir / "index.json", index.dump(2) + "\n");
  return index;
}

}  // namespace spatialpin::synth

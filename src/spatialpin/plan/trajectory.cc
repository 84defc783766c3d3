#include "spatialpin/plan/trajectory.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <tuple>

#include <fmt/format.h>

#include "spatialpin/geometry/interpolation.h"
#include "spatialpin/plan/shape_collision.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

// trajectory.json, schema "spatialpin-trajectory/1" (metres, seconds, world frame):
// {"schema", "object", "object_name", "duration_s", "sample_rate_hz",
//  "poses": [{"t_s", "position_m": [x,y,z], "quaternion_wxyz": [w,x,y,z]}],
//  "waypoints": [{"step", "op", "t_s", "planned": {"position_m", "quaternion_wxyz"},
//                 "resolved": {...}, "offset_m"}],
//  "segments": [{"to_waypoint", "straight", "smoothed", "length_m", "rotation_deg", "duration_s",
//                "planning_ms", "rrt_attempts", "start_offset_m", "goal_offset_m", "approach_m",
//                "resample_tries", "inflation_m", "path_m": [[x,y,z]...]}],
//  "stats": {"clusters", "planning_ms", "path_length_m"}}

namespace spatialpin {
namespace {

constexpr int kRotationChecks = 9;  // slerp samples a segment's inflation is taken over

double Elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A timed piece of the trajectory: translation along a spline or polyline and
// rotation slerped between its ends, both on the same eased parameter.
struct Piece {
  double t0 = 0, duration = 0;
  std::vector<Eigen::Vector3d> polyline;
  std::optional<CubicSpline3> spline;
  Eigen::Quaterniond from, to;

  double Length() const { return spline ? spline->Length() : PathLength(polyline); }

  Eigen::Vector3d PositionAt(double s) const {  // s: arc length (chord parameter for the spline)
    if (spline) return spline->Evaluate(s);
    for (size_t i = 1; i < polyline.size(); ++i) {
      const double l = (polyline[i] - polyline[i - 1]).norm();
      if (s <= l || i + 1 == polyline.size()) return polyline[i - 1] + (polyline[i] - polyline[i - 1]) * (l > 0 ? std::min(s / l, 1.0) : 1.0);
      s -= l;
    }
    return polyline.front();
  }

  Rigid3 At(double t) const {
    const double u = duration > 0 ? std::clamp((t - t0) / duration, 0.0, 1.0) : 1.0;
    const double e = u * u * (3 - 2 * u);  // smoothstep: at rest at both ends
    return Rigid3(Slerp(from, to, e), PositionAt(e * Length()));
  }
};

Eigen::Vector3d Sample(const ResampleRule& rule, const Eigen::Vector3d& goal, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (!rule.sampled[i]) continue;
    const double v = n(rng);
    delta[i] = rule.sign[i] == 0 ? v : rule.sign[i] * std::abs(v);
  }
  return goal + rule.axes * delta;
}

nlohmann::json PoseJson(const Rigid3& pose) {
  const Eigen::Quaterniond& q = pose.rotation;
  return {{"position_m", ToJson(pose.translation)}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

}  // namespace

Box3 SweptExtent(const std::vector<Eigen::Vector3d>& shape, const std::vector<Eigen::Quaterniond>& rotations) {
  Box3 extent;
  for (const auto& q : rotations) extent.extend(RotatedExtent(shape, q.toRotationMatrix()));
  return extent;
}

CollisionWorld SegmentWorld(const std::vector<ObstacleCluster>& clusters, std::optional<double> support_z,
                            const std::vector<Eigen::Vector3d>& shape, const std::vector<Eigen::Quaterniond>& rotations) {
  const Box3 extent = SweptExtent(shape, rotations);
  std::optional<double> floor;
  if (support_z) floor = *support_z - extent.min().z();
  return CollisionWorld(InflateClusters(clusters, extent), floor);
}

std::optional<Eigen::Vector3d> SmallestFreeOffset(const CollisionWorld& world, const Eigen::Vector3d& p, double max_m,
                                                  const std::function<bool(const Eigen::Vector3d&)>& accept) {
  const auto ok = [&](const Eigen::Vector3d& q) { return world.PointFree(q) && (!accept || accept(q)); };
  if (ok(p)) return p;
  constexpr int kDirections = 64;
  std::vector<Eigen::Vector3d> dirs;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < kDirections; ++i) {  // Fibonacci sphere, the first point straight up
    const double z = 1 - 2.0 * i / (kDirections - 1);
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    dirs.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  for (double radius = 1e-3; radius <= max_m + 1e-12; radius += 1e-3)
    for (const auto& d : dirs)  // ordered from up to down: the most upward free one first
      if (ok(p + radius * d)) return p + radius * d;
  return std::nullopt;
}

// A goal farther than this outside the scene is refused (a plan in mm read
// as cm, or 1,000 km away: the fine collision check once spun forever).
constexpr double kGoalMarginM = 2.0;

Trajectory PlanTrajectory(const Scene& scene, int object_id, const std::vector<SemanticWaypoint>& waypoints,
                          const TrajectoryOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  const SceneObject* moving = scene.Find(object_id);
  if (!moving || !moving->ok) throw Error(fmt::format("plan: object {} is not a reconstructed object of the scene", object_id));
  if (waypoints.empty()) throw Error("plan: no waypoints to plan through");
  if (options.speed_m_s <= 0 || options.angular_speed_rad_s <= 0 || options.sample_rate_hz <= 0)
    throw Error("plan: speeds and the sample rate must be positive");
  Trajectory out;
  out.object = object_id;
  out.object_name = moving->name;
  ObstacleOptions obstacle_options = options.obstacles;
  obstacle_options.seed = options.seed;
  const std::vector<ObstacleCluster> clusters = BuildObstacleClusters(scene, object_id, obstacle_options);
  out.clusters = static_cast<int>(clusters.size());
  const std::optional<double> support = SupportHeight(scene);
  const std::vector<Eigen::Vector3d> shape = LocalShape(*moving);
  const ShapeCollision fine(scene, object_id);

  // Planning bounds: the scene's extent and everything in it, with room above.
  Box3 bounds(scene.scene_min_m, scene.scene_max_m);
  if (scene.scene_min_m == scene.scene_max_m) bounds = Box3(moving->Center(), moving->Center());
  for (const auto& c : clusters) bounds.extend(c.box);
  bounds.extend(moving->Center());
  const Box3 allowed(bounds.min().array() - kGoalMarginM, bounds.max().array() + kGoalMarginM);
  for (const auto& w : waypoints) {
    const Eigen::Vector3d& p = w.world_from_object.translation;
    if (!p.allFinite() || !allowed.contains(p))
      throw Error(fmt::format("plan: step {} ({}): the goal ({:.3g}, {:.3g}, {:.3g}) m is more than {} m outside the "
                              "scene's bounds; check the plan's distances and units",
                              w.step + 1, ToString(w.kind), p.x(), p.y(), p.z(), kGoalMarginM));
    bounds.extend(p);
  }
  bounds = Box3(bounds.min().array() - 0.3, bounds.max().array() + 0.3);

  std::mt19937_64 rng(options.seed);
  std::vector<Piece> pieces;
  double t = 0;
  const auto add_piece = [&](std::vector<Eigen::Vector3d> polyline, std::optional<CubicSpline3> spline,
                             const Eigen::Quaterniond& from, const Eigen::Quaterniond& to) {
    Piece p;
    p.t0 = t;
    p.polyline = std::move(polyline);
    p.spline = std::move(spline);
    p.from = from;
    p.to = to;
    p.duration = std::max(p.Length() / options.speed_m_s, AngleBetween(from, to) / options.angular_speed_rad_s);
    t += p.duration;
    pieces.push_back(std::move(p));
    return pieces.back().duration;
  };

  Rigid3 current = waypoints.front().world_from_object;
  out.waypoints.push_back({-1, "start", current, current, 0});
  for (size_t k = 1; k < waypoints.size(); ++k) {
    const SemanticWaypoint& w = waypoints[k];
    const std::string where = fmt::format("plan: step {} ({})", w.step + 1, ToString(w.kind));
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() > options.time_budget_s)
      throw Error(fmt::format("{}: the planning time budget of {} s is spent", where, options.time_budget_s));
    const auto t_segment = std::chrono::steady_clock::now();
    TrajectorySegment seg;
    seg.to_waypoint = static_cast<int>(k);
    const Eigen::Quaterniond from = current.rotation, to = w.world_from_object.rotation;
    std::vector<Eigen::Quaterniond> rotations;
    for (int i = 0; i < kRotationChecks; ++i) rotations.push_back(Slerp(from, to, i / (kRotationChecks - 1.0)));
    const CollisionWorld world = SegmentWorld(clusters, support, shape, rotations);
    const Box3 extent = SweptExtent(shape, rotations);
    seg.inflation_m = extent.max().cwiseMax(-extent.min());
    const Eigen::Vector3d goal = w.world_from_object.translation;
    Eigen::Vector3d p = current.translation;
    Eigen::Vector3d reached = goal, staging = goal;
    RrtResult route;

    if (fine.MotionFree(Rigid3(from, p), Rigid3(to, goal))) {
      // The whole motion is free as it is: no detour, no adjustment.
      route.solved = route.straight = true;
      route.path = {p, goal};
    } else {
      // A start the coarse obstacles cover: leave it by the smallest offset whose
      // leg is finely free, else (the reconstruction has it overlapping a
      // neighbour) by the smallest offset at all.
      if (!world.PointFree(p)) {
        auto free = SmallestFreeOffset(world, p, options.start_offset_max_m, [&](const Eigen::Vector3d& q) {
          return fine.MotionFree(Rigid3(from, p), Rigid3(from, q));
        });
        if (!free) free = SmallestFreeOffset(world, p, options.start_offset_max_m);
        if (!free)
          throw Error(fmt::format("{}: the object's position is in collision and no free point lies within {:.0f} cm",
                                  where, 100 * options.start_offset_max_m));
        seg.start_offset_m = (*free - p).norm();
        add_piece({p, *free}, std::nullopt, from, from);
        p = *free;
      }
      // Where RRT* can take the object to reach goal position g: g itself when
      // the coarse obstacles leave it free, else the nearest coarse-free point
      // with a finely free straight approach when the fine model frees g.
      const auto staging_for = [&](const Eigen::Vector3d& g) -> std::optional<Eigen::Vector3d> {
        if (world.PointFree(g)) return g;
        if (!fine.PoseFree(Rigid3(to, g))) return std::nullopt;
        return SmallestFreeOffset(world, g, options.approach_max_m,
                                  [&](const Eigen::Vector3d& q) { return fine.MotionFree(Rigid3(to, q), Rigid3(to, g)); });
      };
      RrtOptions rrt = options.rrt;
      rrt.seed = options.seed + 7919 * k;
      if (const auto s = staging_for(goal)) {
        staging = *s;
        route = PlanRrtStar(world, p, staging, bounds, rrt);
      }
      seg.rrt_attempts += route.attempts;
      // The goal is truly in collision (or unreachable): resample it by the waypoint's rule.
      double sigma = options.resample_sigma_m;
      for (int round = 0; !route.solved && round < options.resample_rounds; ++round, sigma *= 1.6) {
        std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> candidates;  // goal, staging
        for (int i = 0; i < options.resample_per_round; ++i) {
          const Eigen::Vector3d c = Sample(w.resample, goal, sigma, rng);
          if (const auto s = staging_for(c)) candidates.emplace_back(c, *s);
        }
        std::sort(candidates.begin(), candidates.end(), [&](const auto& a, const auto& b) {
          return (a.first - goal).squaredNorm() < (b.first - goal).squaredNorm();
        });
        for (int i = 0; i < std::min<int>(options.resample_tries_per_round, candidates.size()) && !route.solved; ++i) {
          ++seg.resample_tries;
          route = PlanRrtStar(world, p, candidates[i].second, bounds, rrt);
          seg.rrt_attempts += route.attempts;
          if (route.solved) std::tie(reached, staging) = candidates[i];
        }
      }
    }
    if (!route.solved)
      throw Error(fmt::format("{}: no collision-free path to the waypoint (nor to {} resampled goals around it)", where,
                              seg.resample_tries));
    seg.goal_offset_m = (reached - goal).norm();
    seg.approach_m = (reached - staging).norm();
    seg.straight = route.straight && seg.approach_m == 0 && seg.start_offset_m == 0;
    seg.path = route.path;

    // Smooth with a chord-length spline when it stays free, checked chord by chord.
    std::optional<CubicSpline3> spline;
    if (route.path.size() > 2) {
      CubicSpline3 candidate(route.path);
      const int n = std::max(2, static_cast<int>(std::ceil(candidate.Length() / options.smooth_check_step_m)) + 1);
      if (world.PathFree(candidate.Sample(n))) spline = std::move(candidate);
    }
    seg.smoothed = spline.has_value();
    seg.length_m = (spline ? spline->Length() : PathLength(route.path)) + seg.approach_m;
    seg.rotation_rad = AngleBetween(from, to);
    seg.duration_s = add_piece(route.path, std::move(spline), from, to);
    if (seg.approach_m > 0) {
      seg.duration_s += add_piece({staging, reached}, std::nullopt, to, to);
      seg.path.push_back(reached);
    }
    seg.planning_ms = Elapsed(t_segment);
    current = Rigid3(to, reached);
    out.waypoints.push_back({w.step, ToString(w.kind), w.world_from_object, current, t});
    out.segments.push_back(std::move(seg));
  }

  out.duration_s = t;
  out.sample_rate_hz = options.sample_rate_hz;
  const int count = std::max(2, static_cast<int>(std::ceil(t * options.sample_rate_hz)) + 1);
  size_t piece = 0;
  for (int i = 0; i < count; ++i) {
    const double ti = i + 1 == count ? t : i / options.sample_rate_hz;
    while (piece + 1 < pieces.size() && ti > pieces[piece].t0 + pieces[piece].duration) ++piece;
    out.samples.push_back({ti, pieces.empty() ? current : pieces[piece].At(ti)});
  }
  if (!pieces.empty()) out.samples.back().world_from_object = current;  // exactly the last resolved pose
  out.planning_ms = Elapsed(t_start);
  return out;
}

nlohmann::json TrajectoryToJson(const Trajectory& trajectory) {
  nlohmann::json poses = nlohmann::json::array(), waypoints = nlohmann::json::array(),
                 segments = nlohmann::json::array();
  for (const auto& s : trajectory.samples) {
    nlohmann::json j = PoseJson(s.world_from_object);
    j["t_s"] = s.t_s;
    poses.push_back(j);
  }
  for (const auto& w : trajectory.waypoints)
    waypoints.push_back({{"step", w.step},
                         {"op", w.op},
                         {"t_s", w.t_s},
                         {"planned", PoseJson(w.planned)},
                         {"resolved", PoseJson(w.resolved)},
                         {"offset_m", (w.resolved.translation - w.planned.translation).norm()}});
  double length = 0;
  for (const auto& s : trajectory.segments) {
    length += s.length_m;
    nlohmann::json path = nlohmann::json::array();
    for (const auto& p : s.path) path.push_back(ToJson(p));
    segments.push_back({{"to_waypoint", s.to_waypoint},
                        {"straight", s.straight},
                        {"smoothed", s.smoothed},
                        {"length_m", s.length_m},
                        {"rotation_deg", s.rotation_rad * 180 / M_PI},
                        {"duration_s", s.duration_s},
                        {"planning_ms", s.planning_ms},
                        {"rrt_attempts", s.rrt_attempts},
                        {"start_offset_m", s.start_offset_m},
                        {"goal_offset_m", s.goal_offset_m},
                        {"approach_m", s.approach_m},
                        {"resample_tries", s.resample_tries},
                        {"inflation_m", ToJson(s.inflation_m)},
                        {"path_m", path}});
  }
  return {{"schema", "spatialpin-trajectory/1"},
          {"object", trajectory.object},
          {"object_name", trajectory.object_name},
          {"duration_s", trajectory.duration_s},
          {"sample_rate_hz", trajectory.sample_rate_hz},
          {"poses", poses},
          {"waypoints", waypoints},
          {"segments", segments},
          {"stats", {{"clusters", trajectory.clusters}, {"planning_ms", trajectory.planning_ms}, {"path_length_m", length}}}};
}

}  // namespace spatialpin

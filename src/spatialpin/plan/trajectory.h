#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/plan/collision.h"
#include "spatialpin/plan/obstacles.h"
#include "spatialpin/plan/rrt_planner.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

struct TrajectoryOptions {
  ObstacleOptions obstacles;
  RrtOptions rrt;
  double speed_m_s = 0.15;                 // along the path
  double angular_speed_rad_s = M_PI / 3;   // 60°/s
  double sample_rate_hz = 30;
  double smooth_check_step_m = 0.005;      // spline chords checked exactly at this spacing
  // Collision resolution (appendix "Handling VLM Planning Discrepancies").
  int resample_rounds = 6;
  int resample_per_round = 24;
  int resample_tries_per_round = 3;        // planning attempts on the nearest free samples
  double resample_sigma_m = 0.01;          // first round's standard deviation, widened ×1.6 per round
  double start_offset_max_m = 0.2;         // search radius for a start in collision
  double approach_max_m = 0.2;             // search radius for where a fine-checked approach to a goal starts
  uint64_t seed = 1;                       // k-means, resampling and RRT*
  // Planning stops with an error once this is spent (checked between
  // segments), so a hostile plan cannot hold a worker for ever.
  double time_budget_s = 60;
};

struct TimedPose {
  double t_s = 0;
  Rigid3 world_from_object;
};

struct TrajectoryWaypoint {
  int step = -1;         // plan step (-1 = start)
  std::string op;        // "start" or the manipulation
  Rigid3 planned;        // the semantic pose
  Rigid3 resolved;       // where the trajectory actually passes (free)
  double t_s = 0;
};

struct TrajectorySegment {
  int to_waypoint = 0;
  double start_offset_m = 0;  // the smallest free offset applied to a colliding start (0 when free)
  double goal_offset_m = 0;   // how far resampling moved the goal
  double approach_m = 0;      // the last straight stretch to a goal the inflated obstacles cover, checked finely
  int resample_tries = 0;
  bool straight = false;      // the straight path was free (the fine check for the whole motion, rotation included)
  bool smoothed = false;      // the spline was kept (else the shortcut path)
  double length_m = 0, rotation_rad = 0, duration_s = 0, planning_ms = 0;
  int rrt_attempts = 0;
  Eigen::Vector3d inflation_m = Eigen::Vector3d::Zero();  // obstacle growth used for it
  std::vector<Eigen::Vector3d> path;  // the translation path as planned (shortcut polyline)
};

struct Trajectory {
  int object = -1;
  std::string object_name;
  std::vector<TimedPose> samples;  // at sample_rate_hz, both ends included
  std::vector<TrajectoryWaypoint> waypoints;
  std::vector<TrajectorySegment> segments;
  int clusters = 0;
  double planning_ms = 0;
  double duration_s = 0;
  double sample_rate_hz = 0;
};

// Plans the manipulating object's motion through the waypoints (from
// PlanWaypoints). Each segment is first tried as one straight motion with
// the rotation slerped along it, under the fine model (ShapeCollision). Else
// it is RRT* among the coarse obstacles: the other objects' surface clusters
// and the support plane, grown by the moving shape's world extent over the
// segment's rotations (conservative: a turned object's box is wider than the
// object). A start the coarse model covers leaves by the smallest offset
// whose straight leg is finely free; a goal it covers but the fine model
// frees is reached by RRT* to the nearest coarse-free point with a finely free
// straight approach (so the trajectory ends at the semantic pose); a goal
// that is truly in collision is resampled by the waypoint's rule (widening
// Gaussians, nearest reachable sample first). The path is smoothed by a
// chord-length cubic spline where that stays free (else kept as the shortcut
// polyline), and timed with a smooth start and stop at each waypoint and
// leg. Throws spatialpin::Error naming the step when no free path is found
// within the limits.
Trajectory PlanTrajectory(const Scene& scene, int object_id, const std::vector<SemanticWaypoint>& waypoints,
                          const TrajectoryOptions& options);

// The world extent around the centre of `shape` (LocalShape) over all `rotations`.
Box3 SweptExtent(const std::vector<Eigen::Vector3d>& shape, const std::vector<Eigen::Quaterniond>& rotations);

// The coarse obstacles PlanTrajectory uses for a segment whose rotations are `rotations`.
CollisionWorld SegmentWorld(const std::vector<ObstacleCluster>& clusters, std::optional<double> support_z,
                            const std::vector<Eigen::Vector3d>& shape, const std::vector<Eigen::Quaterniond>& rotations);

// The nearest free point to p (radius steps of 1 mm, 64 directions, the most
// upward one among ties) within max_m that `accept` takes (any free one when
// it is empty); nullopt when there is none.
std::optional<Eigen::Vector3d> SmallestFreeOffset(const CollisionWorld& world, const Eigen::Vector3d& p, double max_m,
                                                  const std::function<bool(const Eigen::Vector3d&)>& accept = {});

// schema "spatialpin-trajectory/1" (see trajectory.cc).
nlohmann::json TrajectoryToJson(const Trajectory& trajectory);

}  // namespace spatialpin

// plan.* stages: RRT* on the fixed peer problems, a two-waypoint task, and
// (in setup, printed once) the trajectory figures on reconstructed synth
// scenes checked against their ground-truth meshes.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "spatialpin/bench/scratch_dir.h"
#include "spatialpin/bench/stages.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/convex_hull.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/pick_stack.h"
#include "spatialpin/plan/rrt_problems.h"
#include "spatialpin/plan/shape_collision.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/reconstruct.h"
#include "spatialpin/util/error.h"

namespace spatialpin::bench {
namespace {

namespace fs = std::filesystem;

const fs::path kRrtProblems = "/work/shared/bench/rrt_problems.json";

BenchSetup RrtProblemsStage() {
  return [] {
    if (!fs::exists(kRrtProblems)) {
      std::fprintf(stderr, "bench plan.rrt_peer_problems: %s is absent; the stage is skipped\n", kRrtProblems.c_str());
      return BenchBody([] {});
    }
    auto problems = std::make_shared<std::vector<RrtProblem>>(ReadRrtProblems(kRrtProblems));
    const RrtProblemStats s = RunRrtProblems(*problems, 5, RrtOptions());
    std::fprintf(stderr,
                 "bench plan.rrt_peer_problems: %d problems x 5 seeds: solved %d/%d, collision-free (exact) %d/%d, "
                 "time median %.2f ms p90 %.2f ms, path median %.3f m (%.2f x straight)\n",
                 static_cast<int>(problems->size()), s.solved, s.runs, s.collision_free, s.solved, s.median_ms, s.p90_ms,
                 s.median_length_m, s.median_length_ratio);
    return BenchBody([problems] { RunRrtProblems(*problems, 1, RrtOptions()); });
  };
}

// A synth scene as a Scene from its ground truth: exact poses, sizes and meshes.
Scene SceneFromTruth(const synth::GeneratedScene& g) {
  Scene s;
  s.camera = g.scene.camera;
  s.world_from_camera = g.scene.world_from_camera;
  s.support_plane = SupportPlane{};
  s.support_plane->height_world = g.scene.table_z;
  s.scene_min_m = Eigen::Vector3d(g.scene.scene_center_xy.x() - 0.5, g.scene.scene_center_xy.y() - 0.5, g.scene.table_z);
  s.scene_max_m = s.scene_min_m + Eigen::Vector3d(1, 1, 0.5);
  for (size_t i = 0; i < g.scene.objects.size(); ++i) {
    const synth::SynthObject& so = g.scene.objects[i];
    const synth::ObjectTruth& t = g.truth[i];
    SceneObject o;
    o.id = so.id;
    o.name = so.name;
    o.ok = true;
    o.world_from_object = Rigid3(Eigen::Matrix3d(t.axes_world), t.center_world);
    o.size_m = t.size_m;
    o.mesh_world = so.primitive.mesh.Transformed(Sim3(so.world_from_object));
    s.objects.push_back(std::move(o));
  }
  return s;
}

// Over the moving object, then pitched toward the target: two waypoints.
MotionPlan TwoWaypointPlan(const Scene& scene, int mover, int target) {
  const SceneObject& t = *scene.Find(target);
  const SceneObject& m = *scene.Find(mover);
  const double up_cm = 100 * (t.size_m.z() / 2 + m.size_m.maxCoeff() / 2) + 4;
  MotionPlan plan = ParseMotionPlanText(fmt::format("translate_tar_obj({0}, {1}, [0, 0, {2:.1f}])\n"
                                                    "rotate_wref({0}, {1}, pitch, 45)\n",
                                                    mover, target, up_cm),
                                        "bench plan");
  ValidateMotionPlan(plan, scene, mover, "bench plan");
  return plan;
}

BenchSetup TwoWaypointStage() {
  return [] {
    synth::SynthOptions options;
    options.min_objects = options.max_objects = 5;
    auto scene = std::make_shared<Scene>(SceneFromTruth(synth::GenerateScene(21, 0, options)));
    const int mover = scene->objects[0].id, target = scene->objects[1].id;
    auto waypoints = std::make_shared<std::vector<SemanticWaypoint>>(PlanWaypoints(TwoWaypointPlan(*scene, mover, target), *scene));
    return BenchBody([scene, waypoints, mover] { PlanTrajectory(*scene, mover, *waypoints, TrajectoryOptions()); });
  };
}

// --- Synth measurement: reconstruct, plan, check against the ground truth. ---

struct Hull {
  std::vector<Eigen::Vector4d> planes;  // n·p + d <= 0 inside
};

Hull HullOf(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& v : mesh.vertices) pts.push_back(v.cast<double>());
  const TriangleMesh h = ConvexHull(pts);
  Hull out;
  for (const auto& f : h.faces) {
    const Eigen::Vector3d a = h.vertices[f[0]].cast<double>(), b = h.vertices[f[1]].cast<double>(),
                          c = h.vertices[f[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    out.planes.emplace_back(n.normalized().x(), n.normalized().y(), n.normalized().z(), -n.normalized().dot(a));
  }
  return out;
}

// How deep p is inside the hull (<= 0 outside).
double Depth(const Hull& h, const Eigen::Vector3d& p) {
  double d = 1e9;
  for (const auto& pl : h.planes) d = std::min(d, -(pl.head<3>().dot(p) + pl.w()));
  return d;
}

// scene world <- synth world: the reconstruction's world differs from the generator's.
Rigid3 SceneWorldFromTruthWorld(const synth::GeneratedScene& g, const Scene& recon) {
  return recon.world_from_camera * g.scene.world_from_camera.Inverse();
}

// The deepest penetration between the moving ground-truth mesh, moved rigidly
// by each of `motions` (scene world, as the trajectory moves the
// reconstructed object), and the other objects' ground-truth meshes: its
// vertices in their hulls or below the table, and their vertices in its hull
// (a corner poking into a face between the vertices).
double GroundTruthPenetration(const synth::GeneratedScene& g, const Scene& recon, const std::vector<Rigid3>& motions,
                              const std::vector<Hull>& hulls, size_t mover_index) {
  const Rigid3 scene_from_gt = SceneWorldFromTruthWorld(g, recon);
  const synth::SynthObject& mover = g.scene.objects[mover_index];
  const TriangleMesh moving = mover.primitive.mesh.Transformed(Sim3(scene_from_gt * mover.world_from_object));
  const Rigid3 gt_from_scene = scene_from_gt.Inverse();
  std::vector<Eigen::Vector3d> others;  // ground-truth world
  for (size_t k = 0; k < g.scene.objects.size(); ++k)
    if (k != mover_index)
      for (const auto& v : g.scene.objects[k].primitive.mesh.Transformed(Sim3(g.scene.objects[k].world_from_object)).vertices)
        others.push_back(v.cast<double>());
  double worst = 0;
  for (const Rigid3& motion : motions) {
    for (const auto& v : moving.vertices) {
      const Eigen::Vector3d p_gt = gt_from_scene * (motion * v.cast<double>());
      worst = std::max(worst, g.scene.table_z - p_gt.z());
      for (size_t k = 0; k < hulls.size(); ++k)
        if (k != mover_index) worst = std::max(worst, Depth(hulls[k], p_gt));
    }
    const Rigid3 start_from_now = (gt_from_scene * motion * scene_from_gt).Inverse();  // ground-truth world
    for (const auto& q : others) worst = std::max(worst, Depth(hulls[mover_index], start_from_now * q));
  }
  return worst;
}

// Over every sample of the trajectory.
double GroundTruthPenetration(const synth::GeneratedScene& g, const Scene& recon, const Trajectory& tr,
                              const std::vector<Hull>& hulls, size_t mover_index) {
  const Rigid3 start_inv = tr.samples.front().world_from_object.Inverse();
  std::vector<Rigid3> motions;
  for (const TimedPose& s : tr.samples) motions.push_back(s.world_from_object * start_inv);
  return GroundTruthPenetration(g, recon, motions, hulls, mover_index);
}

// One line per segment: how the planner had to adjust it.
std::string SegmentNotes(const Trajectory& tr) {
  std::string out;
  for (const TrajectorySegment& s : tr.segments)
    out += fmt::format(" [seg {}: start +{:.1f} cm, goal +{:.1f} cm ({} resamples), inflation {:.1f}/{:.1f}/{:.1f} cm]",
                       s.to_waypoint, 100 * s.start_offset_m, 100 * s.goal_offset_m, s.resample_tries,
                       100 * s.inflation_m.x(), 100 * s.inflation_m.y(), 100 * s.inflation_m.z());
  return out;
}

struct SynthFigures {
  int trajectories = 0, planned = 0, collision_free = 0;
  int goal_free = 0, goal_free_at_goal = 0;  // the semantic goal is free in ground truth / and was reached
  int goal_blocked = 0;                      // the semantic goal collides in ground truth
  int stacks = 0, stacked = 0;
  double max_penetration_m = 0;
};

constexpr double kPenetrationTolerance = 0.002;

SynthFigures MeasureSynth(int scenes, const fs::path& dir) {
  SynthFigures f;
  synth::SynthOptions options;
  options.min_objects = 3;
  options.max_objects = 5;
  for (int i = 0; i < scenes; ++i) {
    const synth::GeneratedScene g = synth::GenerateScene(31, i, options);
    const fs::path folder = dir / g.scene.name;
    synth::WriteGeneratedFrame(g, folder, options, 31);
    const Scene recon = ReconstructScene(LoadFrame(folder));
    const Rigid3 scene_from_gt = SceneWorldFromTruthWorld(g, recon);
    std::vector<Hull> hulls;
    for (const auto& o : g.scene.objects) hulls.push_back(HullOf(o.primitive.mesh.Transformed(Sim3(o.world_from_object))));
    for (size_t m = 0; m < 2 && m < g.scene.objects.size(); ++m) {
      const size_t t = (m + 1) % g.scene.objects.size();
      const int mover = g.scene.objects[m].id, target = g.scene.objects[t].id;
      if (!recon.Find(mover) || !recon.Find(mover)->ok || !recon.Find(target) || !recon.Find(target)->ok) continue;
      const std::string task = fmt::format("{}: task {} over {}", g.scene.name, mover, target);
      // A two-waypoint task, its end compared with the semantic end pose.
      ++f.trajectories;
      try {
        const auto waypoints = PlanWaypoints(TwoWaypointPlan(recon, mover, target), recon);
        const Rigid3& goal = waypoints.back().world_from_object;
        const double goal_pen = GroundTruthPenetration(
            g, recon, {goal * waypoints.front().world_from_object.Inverse()}, hulls, m);
        const bool blocked = goal_pen > kPenetrationTolerance;
        f.goal_blocked += blocked;
        f.goal_free += !blocked;
        const Trajectory tr = PlanTrajectory(recon, mover, waypoints, TrajectoryOptions());
        ++f.planned;
        const double pen = GroundTruthPenetration(g, recon, tr, hulls, m);
        f.max_penetration_m = std::max(f.max_penetration_m, pen);
        f.collision_free += pen <= kPenetrationTolerance;
        const Rigid3& end = tr.samples.back().world_from_object;
        const double miss_m = (end.translation - goal.translation).norm();
        const double miss_rad = AngleBetween(end.rotation, goal.rotation);
        const bool at_goal = miss_m <= 0.01 && miss_rad <= 2 * M_PI / 180;
        f.goal_free_at_goal += !blocked && at_goal;
        if (!at_goal || pen > kPenetrationTolerance) {
          // Free under the fine model of the reconstruction or not: a goal free there that is missed is the
          // planner's fault; a blocked one is the reconstruction's error or the fine model's bounding volumes.
          const bool recon_free = ShapeCollision(recon, mover).PoseFree(goal);
          std::fprintf(stderr, "  %s: ends %.1f cm / %.1f deg from the semantic goal (goal %s in ground truth, %.1f mm; "
                       "%s under the fine model of the reconstruction), penetration %.1f mm;%s\n",
                       task.c_str(), 100 * miss_m, miss_rad * 180 / M_PI, blocked ? "blocked" : "free", 1e3 * goal_pen,
                       recon_free ? "free" : "blocked", 1e3 * pen, SegmentNotes(tr).c_str());
        }
      } catch (const Error& e) {
        std::fprintf(stderr, "  %s: %s\n", task.c_str(), e.what());
      }
      // Pick and stack, checked with the ground truth: the object is released
      // over the target and falls onto it.
      ++f.stacks;
      try {
        const StackPlan plan = PlanStack(recon, mover, target, StackOptions());
        const Trajectory tr = PlanTrajectory(recon, mover, plan.object_waypoints, TrajectoryOptions());
        const double pen = GroundTruthPenetration(g, recon, tr, hulls, m);
        const Rigid3 motion = tr.samples.back().world_from_object * tr.samples.front().world_from_object.Inverse();
        const synth::ObjectTruth& mt = g.truth[m];
        const synth::ObjectTruth& tt = g.truth[t];
        const Rigid3 gt_motion = scene_from_gt.Inverse() * motion * scene_from_gt;
        const Rigid3 released = gt_motion * Rigid3(Eigen::Matrix3d(mt.axes_world), mt.center_world);
        const StackCheck c =
            CheckStack(released, mt.size_m, Rigid3(Eigen::Matrix3d(tt.axes_world), tt.center_world), tt.size_m, 1e9);
        // The gap from the meshes: an OBB's lowest or highest corner is off the mesh's for a tilted round object.
        double released_bottom = 1e9, target_top = -1e9;
        for (const auto& v : g.scene.objects[m].primitive.mesh.Transformed(Sim3(g.scene.objects[m].world_from_object)).vertices)
          released_bottom = std::min(released_bottom, (gt_motion * v.cast<double>()).z());
        for (const auto& v : g.scene.objects[t].primitive.mesh.Transformed(Sim3(g.scene.objects[t].world_from_object)).vertices)
          target_top = std::max(target_top, static_cast<double>(v.z()));
        const double gap = released_bottom - target_top;
        // Falling from above is fine (a short drop); going through the target is not.
        const bool ok = pen <= kPenetrationTolerance && c.com_over_top && gap >= -0.005 && gap <= 0.05;
        f.stacked += ok;
        if (!ok) {
          // The reconstruction's view of the target's top, in the ground truth's frame: an error there beyond
          // the drop height is not the planner's.
          double recon_top = -1e9;
          for (const auto& v : recon.Find(target)->mesh_world.vertices)
            recon_top = std::max(recon_top, (scene_from_gt.Inverse() * v.cast<double>()).z());
          const Eigen::Vector3d centre_error = scene_from_gt.Inverse() * recon.Find(target)->Center() - tt.center_world;
          const Eigen::Vector3d mover_error = scene_from_gt.Inverse() * recon.Find(mover)->Center() - mt.center_world;
          std::fprintf(stderr,
                       "  %s: stack %d onto %d fails: penetration %.1f mm, COM margin %.1f cm, height gap %.1f cm "
                       "(target top reconstructed %.1f cm from the truth, its centre %.1f cm aside; the moving "
                       "object's centre %.1f cm off);%s\n",
                       g.scene.name.c_str(), mover, target, 1e3 * pen, 100 * c.com_margin_m, 100 * gap,
                       100 * (recon_top - target_top), 100 * centre_error.head<2>().norm(), 100 * mover_error.norm(),
                       SegmentNotes(tr).c_str());
        }
      } catch (const Error& e) {
        std::fprintf(stderr, "  %s: stack %d onto %d: %s\n", g.scene.name.c_str(), mover, target, e.what());
      }
    }
  }
  return f;
}

BenchSetup SynthTasksStage() {
  return [] {
    auto dir = std::make_shared<ScratchDir>("plan.synth_tasks");
    const SynthFigures f = MeasureSynth(10, dir->path());
    std::fprintf(stderr,
                 "bench plan.synth_tasks: 10 reconstructed synth scenes: two-waypoint tasks planned %d/%d, "
                 "collision-free against the ground-truth meshes %d/%d (max penetration %.1f mm); semantic goal free "
                 "in ground truth %d/%d, of those ending within 1 cm and 2 deg of it %d/%d (goal truly blocked: %d); "
                 "pick and stack succeeded %d/%d\n",
                 f.planned, f.trajectories, f.collision_free, f.planned, 1e3 * f.max_penetration_m, f.goal_free,
                 f.trajectories, f.goal_free_at_goal, f.goal_free, f.goal_blocked, f.stacked, f.stacks);
    return BenchBody([] {});
  };
}

}  // namespace

void RegisterPlanBenchStages(BenchRegistry& registry) {
  registry.Register("plan.rrt_peer_problems",
                    "RRT* on the 20 fixed peer problems (bench/rrt_problems.json), one seed each; setup prints solved %, "
                    "median/p90 time and path length over 5 seeds",
                    RrtProblemsStage());
  registry.Register("plan.two_waypoint_task",
                    "PlanTrajectory of a two-waypoint task (over the target, pitch 45 deg) in a 5-object synth scene "
                    "with exact geometry, one core",
                    TwoWaypointStage());
  registry.Register("plan.synth_tasks",
                    "untimed body; setup reconstructs 10 synth scenes, plans tasks and pick-and-stack, and prints the "
                    "ground-truth checks",
                    SynthTasksStage());
}

}  // namespace spatialpin::bench

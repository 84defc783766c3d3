// `spatialpin plan`: a user-written motion plan turned into a trajectory.

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/plan/plan_task.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/plan_outputs.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/util/json_file.h"

namespace spatialpin::cli {

void RegisterPlanCommand(CLI::App& app) {
  struct Args {
    std::string scene, plan, out;
    int object = -1;
    uint64_t seed = 1;
    bool force = false, no_video = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Plan a motion (rotate_self / rotate_wref / translate_tar_obj / translate_direc_axis steps) in a scene: "
              "plan.json, trajectory.json, animation.glb, video.mp4");
  cmd->add_option("scene", a->scene, "Scene folder written by `spatialpin scene`")->required();
  cmd->add_option("--plan", a->plan, "The motion plan: text as a model writes it, or .json")->required();
  cmd->add_option("--object", a->object, "Manipulating object id (default: the plan's)");
  cmd->add_option("-o,--out", a->out, "Output folder")->required();
  cmd->add_option("--seed", a->seed, "Seed for the obstacle clusters, resampling and RRT*")->capture_default_str();
  cmd->add_flag("--no-video", a->no_video, "Skip the rendered video");
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  cmd->callback([a] {
    const SceneFolder folder = LoadSceneFolder(a->scene);
    TrajectoryOptions options;
    options.seed = a->seed;
    const PlannedTask task = PlanTask(ReadMotionPlan(a->plan), folder.scene, a->object, a->plan, options);
    const MotionPlan& plan = task.plan;
    const Trajectory& trajectory = task.trajectory;
    PrepareOutputDir(a->out, "trajectory.json", a->force, a->scene);
    const std::filesystem::path out(a->out);
    WriteJsonFileAtomic(out / "plan.json", MotionPlanToJson(plan));
    const auto video = WriteTrajectoryOutputs(folder, trajectory, out, !a->no_video);
    double length = 0, moved = 0;
    for (const auto& s : trajectory.segments) length += s.length_m;
    for (const auto& w : trajectory.waypoints) moved = std::max(moved, (w.resolved.translation - w.planned.translation).norm());
    std::printf("plan: object %d (%s), %zu steps, path %.1f cm, %.2f s, planned in %.0f ms; largest waypoint "
                "adjustment %.1f cm\n",
                trajectory.object, trajectory.object_name.c_str(), plan.steps.size(), 100 * length, trajectory.duration_s,
                trajectory.planning_ms, 100 * moved);
    std::printf("wrote %s/{plan.json,trajectory.json,animation.glb%s}\n", a->out.c_str(),
                video.empty() ? "" : fmt::format(",{}", video.filename().string()).c_str());
  });
}

}  // namespace spatialpin::cli

// `spatialpin stack`: pick one object and stack it on another, with the grasp
// and drop heights from the objects' sizes (direct 3D policy) or from the
// VLM's reasoning about what the objects are (vlm policy).

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/pipeline/planning_scene.h"
#include "spatialpin/plan/pick_stack.h"
#include "spatialpin/plan/stack_task.h"
#include "spatialpin/plan/plan_outputs.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

void RegisterStackCommand(CLI::App& app) {
  struct Args {
    std::string input, out, policy = "direct";
    int pick = -1, onto = -1;
    double drop_cm = 1.0, grasp_fraction = 0.5;
    bool force = false, no_video = false;
    SceneFlags flags;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "stack", "Pick an object and stack it on another: stack.json (end-effector waypoints and trajectory, grasp "
               "policy, geometric success check), trajectory.json, animation.glb, video.mp4");
  cmd->add_option("input", a->input, "Scene folder (from `spatialpin scene`) or frame folder (reconstructed first)")
      ->required();
  cmd->add_option("--pick", a->pick, "Id of the object to pick")->required();
  cmd->add_option("--onto", a->onto, "Id of the object to stack it on")->required();
  cmd->add_option("-o,--out", a->out, "Output folder")->required();
  cmd->add_option("--policy", a->policy,
                  "direct: grasp and drop heights from the options below | vlm: the VLM reasons about the objects' "
                  "materials for grip, grasp and drop height (implies --vlm; see --vlm-*)")
      ->capture_default_str()
      ->check(CLI::IsMember({"direct", "vlm"}));
  CLI::Option* drop = cmd->add_option("--drop-height-cm", a->drop_cm, "Release this far above the target's top")
                          ->capture_default_str()
                          ->check(CLI::Range(0.0, 20.0));
  CLI::Option* grasp =
      cmd->add_option("--grasp-fraction", a->grasp_fraction, "Grasp height above the object's bottom, × its height")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 1.0));
  AddSceneFlags(cmd, &a->flags);
  cmd->add_flag("--no-video", a->no_video, "Skip the rendered video");
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  cmd->callback([a, cmd, drop, grasp] {
    const bool use_vlm = a->policy == "vlm";
    if (use_vlm && (drop->count() > 0 || grasp->count() > 0))
      throw Error("stack: --policy vlm chooses the grasp and drop heights; leave out --grasp-fraction and --drop-height-cm");
    a->flags.vlm = a->flags.vlm || use_vlm;
    const ScenePipeline pipeline(ToPipelineOptions(a->flags, *cmd));
    PrepareOutputDir(a->out, "stack.json", a->force, a->input);
    const PlanningScene planning = LoadPlanningScene(pipeline, a->input, a->out);
    const SceneFolder& folder = planning.folder;
    StackOptions stack;
    stack.drop_height_m = a->drop_cm / 100;
    stack.grasp_height_fraction = a->grasp_fraction;
    std::optional<GraspReply> reasoned;
    if (use_vlm) reasoned = planning.conversation->ReasonGrasp(folder.scene, a->pick, a->onto);
    TrajectoryOptions options;
    options.seed = a->flags.opt.seed;  // --seed also seeds the obstacle clusters, resampling and RRT*
    const StackedTask task = StackTask(folder.scene, a->pick, a->onto, stack, options, reasoned ? &*reasoned : nullptr);
    const Trajectory& trajectory = task.trajectory;
    const StackCheck& check = task.check;
    const SceneObject& object = *folder.scene.Find(a->pick);
    const SceneObject& target = *folder.scene.Find(a->onto);
    const std::filesystem::path out(a->out);
    WriteJsonFileAtomic(out / "stack.json", task.json);
    const auto video = WriteTrajectoryOutputs(folder, trajectory, out, !a->no_video);
    if (reasoned)
      std::printf("stack: the VLM chose a %s grip at %.0f %% of the height and a %.1f cm drop: %s\n",
                  reasoned->firm ? "firm" : "normal", 100 * reasoned->grasp_height_fraction,
                  100 * reasoned->drop_height_m, reasoned->reasoning.c_str());
    std::printf("stack: object %d (%s) onto %d (%s): %s (gap %.1f cm, centre %.1f cm inside the top face); planned in "
                "%.0f ms\n",
                object.id, object.name.c_str(), target.id, target.name.c_str(), check.success ? "stacked" : "not stacked",
                100 * check.height_gap_m, 100 * check.com_margin_m, trajectory.planning_ms);
    std::printf("wrote %s/{stack.json,trajectory.json,animation.glb%s}\n", a->out.c_str(),
                video.empty() ? "" : fmt::format(",{}", video.filename().string()).c_str());
  });
}

}  // namespace spatialpin::cli

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/commands.h"
#include "spatialpin/cli/output_dir.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/reason/scene_outputs.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/perception.h"
#include "spatialpin/scene/reconstruct.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

void RegisterSceneCommand(CLI::App& app) {
  struct Args {
    std::string frame, out, shot_angle;
    bool json = false, depth_lift = false, force = false;
    ReconstructOptions opt;
    PerceptionOptions perception;
    bool one_step = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "scene", "Reconstruct a frame folder as a metric 3D scene: scene.json, context.txt, axes.png, meshes/, scene.glb");
  cmd->add_option("frame", a->frame, "Frame folder (rgb, depth, camera.json, masks/, optional meshes/)")->required();
  cmd->add_option("-o,--out", a->out, "Output folder")->required();
  cmd->add_option("--shot-angle", a->shot_angle, "World frame from the shot angle: horizontal|top-down|bottom-up "
                                                 "(default: the support plane's up normal)");
  cmd->add_flag("--depth-lift", a->depth_lift, "Reconstruct every object from its depth even when a mesh is given");
  cmd->add_option("--icosphere-level", a->opt.templates.icosphere_level, "Template views: level 3 = 642 views")
      ->check(CLI::Range(0, 4));
  cmd->add_option("--template-alpha", a->opt.templates.weights.alpha, "Weight of the paper's area term");
  cmd->add_option("--template-beta", a->opt.templates.weights.beta, "Weight of the paper's Hu-moment term");
  cmd->add_option("--template-gamma", a->opt.templates.weights.gamma, "Weight of the silhouette IoU term");
  cmd->add_option("--threads", a->opt.templates.threads, "Threads for template matching (0 = all cores)");
  cmd->add_option("--seed", a->opt.seed, "Seed for RANSAC and the OBB search");
  cmd->add_option("--depth", a->perception.depth, "Depth backend: sensor (depth.png) | onnx:MODEL.onnx | kserve:URL#MODEL");
  cmd->add_option("--intrinsics", a->perception.intrinsics,
                  "Camera backend: given (camera.json) | fov:DEG | exif | onnx:MODEL.onnx | kserve:URL#MODEL");
  cmd->add_option("--model-card", a->perception.models.card_path, "JSON model card for an onnx:/kserve: backend");
  cmd->add_option("--segmenter", a->perception.segmenter,
                  "Masks: files (masks/) | box-depth | grabcut, prompted by objects.json boxes");
  cmd->add_flag("--one-step", a->one_step, "With a segmenter: skip the two-step occlusion-free segmentation");
  cmd->add_option("--inpainter", a->perception.inpainter, "Inpainting for the two-step segmentation: telea | navier-stokes");
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  cmd->add_flag("--json", a->json, "Print the scene as JSON");
  cmd->callback([a] {
    if (!a->shot_angle.empty()) {
      a->opt.coarse.shot_angle = ParseShotAngle(a->shot_angle);
      if (!a->opt.coarse.shot_angle)
        throw Error(fmt::format("--shot-angle '{}': expected horizontal, top-down or bottom-up", a->shot_angle));
    }
    a->opt.use_given_meshes = !a->depth_lift;
    Frame frame = LoadFrame(a->frame);
    a->perception.two_step = !a->one_step;
    const auto steps = ApplyPerception(frame, a->perception);
    PrepareOutputDir(a->out, "scene.json", a->force, a->frame);
    if (steps) WriteTwoStepOutputs(*steps, std::filesystem::path(a->out) / "segmentation");
    Scene scene = ReconstructScene(frame, a->opt);
    WriteSceneOutputs(scene, frame.rgb, a->out);
    int ok = 0;
    for (const auto& o : scene.objects) ok += o.ok;
    if (a->json) {
      std::printf("%s\n", SceneToJson(scene).dump(2).c_str());
    } else {
      std::printf("scene: %d of %zu objects reconstructed (frame: %s)\n", ok, scene.objects.size(),
                  scene.frame_source.c_str());
      for (const auto& o : scene.objects)
        if (!o.ok) std::printf("  object %d (%s) failed: %s\n", o.id, o.name.c_str(), o.failure_reason.c_str());
      std::printf("wrote %s/{scene.json,context.txt,axes.png,scene.glb,meshes/}\n", a->out.c_str());
    }
  });
}

}  // namespace spatialpin::cli

#include "spatialpin/cli/scene_flags.h"

#include <fmt/format.h>

#include "spatialpin/cli/vlm_options.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

void AddSceneFlags(CLI::App* cmd, SceneFlags* f, bool with_vlm) {
  cmd->add_option("--shot-angle", f->shot_angle,
                  "World frame from the shot angle: horizontal|top-down|bottom-up "
                  "(default: the VLM's conclusion with --vlm, else the support plane)");
  cmd->add_flag("--depth-lift", f->depth_lift, "Reconstruct every object from its depth even when a mesh is given");
  cmd->add_option("--icosphere-level", f->opt.templates.icosphere_level, "Template views: level 3 = 642 views")
      ->check(CLI::Range(0, 4));
  cmd->add_option("--template-alpha", f->opt.templates.weights.alpha, "Weight of the paper's area term");
  cmd->add_option("--template-beta", f->opt.templates.weights.beta, "Weight of the paper's Hu-moment term");
  cmd->add_option("--template-gamma", f->opt.templates.weights.gamma, "Weight of the silhouette IoU term");
  cmd->add_option("--threads", f->opt.templates.threads, "Threads for template matching (0 = all cores)");
  cmd->add_option("--seed", f->opt.seed, "Seed for RANSAC and the OBB search");
  cmd->add_option("--config", f->config,
                  "Models config file (JSON: depth, intrinsics, segmenter, detector, inpainter, reconstructor; "
                  "flags override it)");
  cmd->add_option("--depth", f->depth,
                  "Depth backend: sensor (depth.png) | onnx:MODEL.onnx|CARD.json | torchscript:MODEL.pt|CARD.json | "
                  "kserve:URL#MODEL");
  cmd->add_option(
      "--intrinsics", f->intrinsics,
      "Camera backend: given (camera.json) | fov:DEG | exif | onnx:MODEL.onnx|CARD.json | "
      "torchscript:MODEL.pt|CARD.json | kserve:URL#MODEL");
  cmd->add_option("--model-card", f->model_card, "JSON model card for the --depth / --intrinsics model");
  cmd->add_option("--segmenter", f->segmenter,
                  "Masks: files (masks/; rgbd when the frame has depth and boxes but no masks) | rgbd | box-depth | grabcut | onnx:MODEL.onnx|CARD.json | torchscript:MODEL.pt|CARD.json | kserve:URL#MODEL "
                  "(box-prompted), prompted by objects.json boxes");
  cmd->add_option("--detector", f->detector,
                  "Text prompts: torchscript:CARD.json (OWL-ViT style, in-process) | kserve:URL#MODEL, detecting "
                  "each object's description as the segmenter's box");
  cmd->add_flag("--one-step", f->one_step, "With a segmenter: skip the two-step occlusion-free segmentation");
  cmd->add_option(
      "--inpainter", f->inpainter,
      "Inpainting for the two-step segmentation: telea | ns | onnx:MODEL.onnx|CARD.json | "
      "torchscript:MODEL.pt|CARD.json | kserve:URL#MODEL");
  cmd->add_option("--reconstructor", f->reconstructor,
                  "Object meshes: auto (meshes/ when given, else depth-lift) | file | depth-lift | http:URL "
                  "(image-to-3D service)");
  cmd->add_option("--ablation", f->ablation,
                  "The paper's ablations: none | no-2d (names only to the segmenter) | no-coarse (no metric scale, "
                  "image plane 1 m wide, no canonicalization) | no-fine (2D centre back-projected, no scale "
                  "calibration) | no-3d (the visible pixels' points)")
      ->check(CLI::IsMember(AblationNames()));
  if (with_vlm) {
    cmd->add_flag("--vlm", f->vlm,
                  "Progressive prompting with a VLM: objects (the segmenter's text prompts), canonicalization (the "
                  "world frame), spatial context (see --vlm-* and the VLM backends section of the README)");
    AddVlmOptions(cmd, &f->vlm_options);
  }
}

PipelineOptions ToPipelineOptions(const SceneFlags& f, const CLI::App& cmd) {
  PipelineOptions o;
  o.reconstruct = f.opt;
  if (!f.shot_angle.empty()) {
    o.shot_angle = ParseShotAngle(f.shot_angle);
    if (!o.shot_angle)
      throw Error(fmt::format("--shot-angle '{}': expected horizontal, top-down or bottom-up", f.shot_angle));
  }
  o.config = f.config;
  const auto given = [&](const char* flag, const std::string& value) {
    return cmd.count(flag) > 0 ? std::optional<std::string>(value) : std::nullopt;
  };
  o.depth = given("--depth", f.depth);
  o.intrinsics = given("--intrinsics", f.intrinsics);
  o.segmenter = given("--segmenter", f.segmenter);
  o.detector = given("--detector", f.detector);
  o.inpainter = given("--inpainter", f.inpainter);
  o.reconstructor = given("--reconstructor", f.reconstructor);
  o.model_card = f.model_card;
  o.depth_lift = f.depth_lift;
  o.two_step = !f.one_step;
  o.ablation = ParseAblation(f.ablation);
  if (f.vlm) o.vlm = f.vlm_options;
  return o;
}

}  // namespace spatialpin::cli

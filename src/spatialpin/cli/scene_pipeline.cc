#include "spatialpin/cli/scene_pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "spatialpin/cli/vlm_options.h"
#include "spatialpin/eval/batch/rate_limited_vlm.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/image/file_bytes.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/reason/scene_outputs.h"
#include "spatialpin/reason/vlm_object_match.h"
#include "spatialpin/scene/coarse3d.h"
#include "spatialpin/scene/json_read.h"
#include "spatialpin/scene/object_proposals.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {
namespace fs = std::filesystem;

namespace {

// The pipeline's reconstructor, telling the progress hook which object it
// starts (the pose search and placement that follow count toward it) and,
// from the second on, the time the rest will take at the pace so far. One
// per frame: objects are reconstructed one after another.
class ReportingReconstructor : public Reconstructor {
 public:
  ReportingReconstructor(const Reconstructor& inner, const Frame& frame, const SceneProgress& progress)
      : inner_(inner), frame_(frame), progress_(progress) {}
  std::string Name() const override { return inner_.Name(); }
  Reconstruction Reconstruct(const ReconstructionInput& input) const override {
    const auto& objects = frame_.objects;
    const auto it =
        std::find_if(objects.begin(), objects.end(), [&](const FrameObject& o) { return o.id == input.object_id; });
    const std::string name = it != objects.end() && !it->name.empty() ? it->name : "object";
    const auto now = std::chrono::steady_clock::now();
    if (started_ == 0) first_ = now;
    std::string left;
    if (started_ > 0) {
      const double per_object = std::chrono::duration<double>(now - first_).count() / started_;
      left = fmt::format(", about {:.1f} s left", per_object * (objects.size() - started_));
    }
    ++started_;
    progress_(fmt::format("object {}/{}: {} (id {}){}", it - objects.begin() + 1, objects.size(), name, input.object_id,
                          left));
    return inner_.Reconstruct(input);
  }

 private:
  const Reconstructor& inner_;
  const Frame& frame_;
  const SceneProgress& progress_;
  mutable int started_ = 0;
  mutable std::chrono::steady_clock::time_point first_;
};

}  // namespace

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
                  "Depth backend: sensor (depth.png) | onnx:MODEL.onnx|CARD.json | kserve:URL#MODEL");
  cmd->add_option(
      "--intrinsics", f->intrinsics,
      "Camera backend: given (camera.json) | fov:DEG | exif | onnx:MODEL.onnx|CARD.json | kserve:URL#MODEL");
  cmd->add_option("--model-card", f->model_card, "JSON model card for the --depth / --intrinsics model");
  cmd->add_option("--segmenter", f->segmenter,
                  "Masks: files (masks/) | box-depth | grabcut | onnx:MODEL.onnx|CARD.json | kserve:URL#MODEL "
                  "(box-prompted), prompted by objects.json boxes");
  cmd->add_option("--detector", f->detector,
                  "Text prompts: kserve:URL#MODEL detecting each object's description as the segmenter's box");
  cmd->add_flag("--one-step", f->one_step, "With a segmenter: skip the two-step occlusion-free segmentation");
  cmd->add_option(
      "--inpainter", f->inpainter,
      "Inpainting for the two-step segmentation: telea | ns | onnx:MODEL.onnx|CARD.json | kserve:URL#MODEL");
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

ScenePipeline::ScenePipeline(const SceneFlags& f, const CLI::App& cmd) : opt_(f.opt) {
  if (!f.shot_angle.empty()) {
    opt_.coarse.shot_angle = ParseShotAngle(f.shot_angle);
    if (!opt_.coarse.shot_angle)
      throw Error(fmt::format("--shot-angle '{}': expected horizontal, top-down or bottom-up", f.shot_angle));
    explicit_shot_angle_ = true;
  }
  if (f.depth_lift && !f.reconstructor.empty() && f.reconstructor != "depth-lift")
    throw Error("--depth-lift contradicts --reconstructor " + f.reconstructor);
  // The config file first, then each flag given replaces its entry.
  models_ = f.config.empty() ? ModelsConfig{} : ModelsConfig::Load(f.config);
  const auto override_with = [&](const char* flag, const std::string& value, BackendChoice& choice) {
    if (cmd.count(flag) > 0) choice = {value, {}};
  };
  override_with("--depth", f.depth, models_.depth);
  override_with("--intrinsics", f.intrinsics, models_.intrinsics);
  override_with("--segmenter", f.segmenter, models_.segmenter);
  override_with("--detector", f.detector, models_.detector);
  override_with("--inpainter", f.inpainter, models_.inpainter);
  override_with("--reconstructor", f.reconstructor, models_.reconstructor);
  if (f.depth_lift) models_.reconstructor = {"depth-lift", {}};
  if (!f.model_card.empty()) models_.depth.options.card_path = models_.intrinsics.options.card_path = f.model_card;
  perception_ = PerceptionFromConfig(models_);
  perception_.two_step = !f.one_step;
  reconstructor_ = MakeReconstructor(models_.reconstructor.spec, opt_.lift, models_.reconstructor.options.kserve);
  opt_.reconstructor = reconstructor_.get();

  ablation_ = ParseAblation(f.ablation);
  const AblationSwitches sw = SwitchesFor(ablation_);
  if (!sw.canonicalization && !explicit_shot_angle_) opt_.coarse.shot_angle = ShotAngle::kHorizontal;
  if (!sw.raycast_placement) {
    opt_.raycast_placement = false;
    opt_.fit.align_depth = opt_.fit.refine_pose = false;
  }
  if (!sw.scale_calibration) opt_.fit.max_scale_iterations = 0;
  opt_.object_reconstruction = sw.object_reconstruction;

  if (f.vlm) {
    vlm_ = MakeVlm(f.vlm_options);
    active_vlm_ = vlm_.get();
    vlm_pipeline_options_.ablation = ablation_;
  }
}

void ScenePipeline::LimitVlmRate(batch::TokenBucket& bucket) {
  if (!vlm_) return;
  rate_limited_vlm_ = std::make_unique<batch::RateLimitedVlm>(*vlm_, bucket);
  active_vlm_ = rate_limited_vlm_.get();
}

std::shared_ptr<VlmPipeline> ScenePipeline::StartConversation(const cv::Mat& bgr) const {
  return active_vlm_ ? std::make_shared<VlmPipeline>(*active_vlm_, bgr, vlm_pipeline_options_) : nullptr;
}

SceneResult ScenePipeline::Reconstruct(const fs::path& frame_dir) const { return Reconstruct(frame_dir, nullptr); }

SceneResult ScenePipeline::Reconstruct(const fs::path& frame_dir, const SceneProgress& progress) const {
  const SceneProgress step = [&](const std::string& what) {
    if (progress) progress(what);
  };
  SceneResult r;
  r.frame = LoadFrame(frame_dir);
  Frame& frame = *r.frame;
  const AblationSwitches sw = SwitchesFor(ablation_);
  r.conversation = StartConversation(frame.rgb);
  if (NeedsObjectProposals(frame, !perception_.detector.spec.empty())) {
    // No boxes: the objects standing on the support plane, named by the VLM
    // from the numbered marks (set-of-marks) or "object <n>".
    step("object proposals");
    const std::vector<ObjectProposal> proposals = ProposeObjects(frame.rgb, frame.depth_m, *frame.camera);
    std::vector<std::string> names;
    if (r.conversation && !proposals.empty()) {
      std::vector<cv::Mat> masks;
      for (const ObjectProposal& p : proposals) masks.push_back(p.mask);
      step("VLM regions");
      names = r.conversation->NameMarkedRegions(DrawNumberedMarks(frame.rgb, masks), int(proposals.size()));
    }
    AdoptProposals(frame, proposals, names);
  }
  if (r.conversation) {
    step("VLM objects");
    AttachVlmDescriptions(frame.objects, r.conversation->UnderstandObjects(frame.objects), sw);
  }
  step("perception");
  r.steps = ApplyPerception(frame, perception_);

  ReconstructOptions opt = opt_;
  if (r.steps)
    for (const ObjectSegmentation& s : r.steps->objects) opt.object_images[s.id] = s.inpainted_bgr;
  if (!sw.metric_scene_size && frame.camera && !frame.depth_m.empty())
    frame.depth_m = DepthForImagePlaneWidth(frame.depth_m, *frame.camera, sw.image_plane_width_m);
  if (r.conversation && sw.canonicalization && frame.camera && !frame.depth_m.empty()) {
    // The VLM judges the shot angle from the extents a level camera sees.
    cv::Mat objects_mask = cv::Mat::zeros(frame.rgb.size(), CV_8U);
    for (const auto& [id, m] : frame.masks) objects_mask |= m;
    CoarseSceneOptions level = opt.coarse;
    level.shot_angle = ShotAngle::kHorizontal;
    const CoarseScene cs = EstimateCoarseScene(frame.depth_m, *frame.camera, objects_mask, level, opt.seed);
    step("VLM canonicalization");
    const ShotAngle angle = r.conversation->Canonicalize(cs.scene_min_m, cs.scene_max_m);
    if (!explicit_shot_angle_) opt.coarse.shot_angle = angle;
  }
  step(fmt::format("scene size and support plane ({} objects)", frame.objects.size()));
  const ReportingReconstructor reporting(*reconstructor_, frame, step);
  opt.reconstructor = &reporting;
  r.scene = ReconstructScene(frame, opt);
  if (r.conversation) {
    step("VLM context");
    r.conversation->UnderstandContext(r.scene);
  }
  return r;
}

SceneResult ScenePipeline::LoadOrReconstruct(const fs::path& path) const {
  if (!fs::is_directory(path))
    throw Error(
        fmt::format("{}: not a folder (expected a frame folder or a `spatialpin scene` output)", path.string()));
  if (!fs::exists(path / "scene.json")) return Reconstruct(path);
  SceneResult r;
  r.scene = ReadSceneFolder(path);
  if (!r.scene.frame_dir.empty() && fs::is_directory(r.scene.frame_dir)) {
    try {
      r.frame = LoadFrame(r.scene.frame_dir);
    } catch (const Error&) {
      // Image cues are optional for a saved scene; the VLM below says when it needs them.
    }
  }
  r.conversation = ContextConversation(r.scene, r.frame ? r.frame->rgb : cv::Mat(), path.string());
  return r;
}

std::shared_ptr<VlmPipeline> ScenePipeline::ContextConversation(const Scene& scene, const cv::Mat& bgr,
                                                                const std::string& where) const {
  if (!active_vlm_) return nullptr;
  if (bgr.empty())
    throw Error(fmt::format("{}: the VLM needs the scene's image, but its frame folder '{}' does not load", where,
                            scene.frame_dir));
  std::shared_ptr<VlmPipeline> conversation = StartConversation(bgr);
  conversation->UnderstandContext(scene);
  return conversation;
}

nlohmann::json ScenePipeline::Describe() const {
  return {{"depth", models_.depth.spec},
          {"intrinsics", models_.intrinsics.spec},
          {"segmenter", models_.segmenter.spec},
          {"detector", models_.detector.spec},
          {"inpainter", models_.inpainter.spec},
          {"reconstructor", models_.reconstructor.spec},
          {"ablation", ToString(ablation_)},
          {"vlm", vlm_ ? vlm_->Name() : std::string("none")},
          {"seed", opt_.seed}};
}

void WriteSceneResult(SceneResult& r, const fs::path& out) {
  if (r.steps) WriteTwoStepOutputs(*r.steps, out / "segmentation");
  WriteSceneOutputs(r.scene, r.frame ? r.frame->rgb : cv::Mat(), out);
  if (r.conversation) {
    WriteFileAtomic(out / "vlm_context.txt", r.conversation->Context() + "\n");
    nlohmann::json turns = nlohmann::json::array();
    for (const VlmMessage& m : r.conversation->History())
      turns.push_back({{"role", m.role}, {"text", m.text}, {"images", m.images.size()}});
    WriteJsonFileAtomic(out / "vlm_transcript.json", turns);
  }
}

}  // namespace spatialpin::cli

#include "spatialpin/models/registry.h"
#include "spatialpin/pipeline/scene_pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "spatialpin/models/backends/rate_limited_vlm.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/reason/vlm_object_match.h"
#include "spatialpin/scene/coarse3d.h"
#include "spatialpin/scene/object_proposals.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/reason/vlm_conversation.h"
#include "spatialpin/scene/axes_overlay.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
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

ScenePipeline::ScenePipeline(const PipelineOptions& o) : opt_(o.reconstruct) {
  if (o.shot_angle) {
    opt_.coarse.shot_angle = o.shot_angle;
    explicit_shot_angle_ = true;
  }
  if (o.depth_lift && o.reconstructor && *o.reconstructor != "depth-lift")
    throw Error("--depth-lift contradicts --reconstructor " + *o.reconstructor);
  // The config file first, then each backend the options set replaces its entry.
  models_ = o.config.empty() ? ModelsConfig{} : ModelsConfig::Load(o.config);
  const auto override_with = [](const std::optional<std::string>& value, BackendChoice& choice) {
    if (value) choice = {*value, {}};
  };
  override_with(o.depth, models_.depth);
  override_with(o.intrinsics, models_.intrinsics);
  override_with(o.segmenter, models_.segmenter);
  override_with(o.detector, models_.detector);
  override_with(o.inpainter, models_.inpainter);
  override_with(o.reconstructor, models_.reconstructor);
  if (o.depth_lift) models_.reconstructor = {"depth-lift", {}};
  if (!o.model_card.empty()) models_.depth.options.card_path = models_.intrinsics.options.card_path = o.model_card;
  PerceptionOptions perception = PerceptionFromConfig(models_);
  perception.two_step = o.two_step;
  perception_ = std::make_unique<Perception>(perception);
  reconstructor_ = MakeReconstructor(models_.reconstructor.spec, opt_.lift, models_.reconstructor.options.kserve);
  opt_.reconstructor = reconstructor_.get();

  ablation_ = o.ablation;
  const AblationSwitches sw = SwitchesFor(ablation_);
  if (!sw.canonicalization && !explicit_shot_angle_) opt_.coarse.shot_angle = ShotAngle::kHorizontal;
  if (!sw.raycast_placement) {
    opt_.raycast_placement = false;
    opt_.fit.align_depth = opt_.fit.refine_pose = false;
  }
  if (!sw.scale_calibration) opt_.fit.max_scale_iterations = 0;
  opt_.object_reconstruction = sw.object_reconstruction;

  if (o.vlm) {
    vlm_ = MakeVlm(*o.vlm);
    active_vlm_ = vlm_.get();
    vlm_pipeline_options_.ablation = ablation_;
    vlm_pipeline_options_.reprompts = o.vlm->reprompts;
    vlm_max_image_side_ = o.vlm->max_image_side;
  }
}

ScenePipeline::~ScenePipeline() = default;

void ScenePipeline::LimitVlmRate(TokenBucket& bucket) {
  if (!vlm_) return;
  rate_limited_vlm_ = std::make_unique<RateLimitedVlm>(*vlm_, bucket);
  active_vlm_ = rate_limited_vlm_.get();
}

std::shared_ptr<VlmPipeline> ScenePipeline::StartConversation(const cv::Mat& bgr) const {
  return active_vlm_ ? std::make_shared<VlmPipeline>(*active_vlm_, bgr, vlm_pipeline_options_) : nullptr;
}

SceneResult ScenePipeline::Reconstruct(const fs::path& frame_dir) const { return Reconstruct(frame_dir, nullptr); }

SceneResult ScenePipeline::Reconstruct(const fs::path& frame_dir, const SceneProgress& progress) const {
  return Reconstruct(LoadFrame(frame_dir), progress);
}

SceneResult ScenePipeline::Reconstruct(Frame loaded, const SceneProgress& progress) const {
  const SceneProgress step = [&](const std::string& what) {
    if (progress) progress(what);
  };
  SceneResult r;
  r.frame = std::move(loaded);
  Frame& frame = *r.frame;
  const AblationSwitches sw = SwitchesFor(ablation_);
  r.conversation = StartConversation(frame.rgb);
  if (NeedsObjectProposals(frame, !models_.detector.spec.empty())) {
    // No boxes: the objects standing on the support plane, named by the VLM
    // from the numbered marks (set-of-marks) or "object <n>".
    step("object proposals");
    const std::vector<ObjectProposal> proposals = ProposeObjects(frame.rgb, frame.depth_m, *frame.camera);
    std::vector<std::string> names;
    std::vector<cv::Mat> masks;
    for (const ObjectProposal& p : proposals) masks.push_back(p.mask);
    r.marks = DrawNumberedMarks(frame.rgb, masks);
    if (r.conversation && !proposals.empty()) {
      step("VLM regions");
      names = r.conversation->NameMarkedRegions(r.marks, int(proposals.size()));
    }
    AdoptProposals(frame, proposals, names);
    for (std::size_t i = 0; i < proposals.size(); ++i) r.proposal_masks[frame.objects[i].id] = proposals[i].mask;
  }
  if (r.conversation) {
    step("VLM objects");
    AttachVlmDescriptions(frame.objects, r.conversation->UnderstandObjects(frame.objects), sw);
  }
  step("perception");
  r.steps = perception_->Apply(frame);

  ReconstructOptions opt = opt_;
  if (r.steps)
    for (const ObjectSegmentation& s : r.steps->objects) opt.object_images[s.id] = s.inpainted_bgr;
  if (!sw.metric_scene_size && frame.camera && !frame.depth_m.empty())
    frame.depth_m = DepthForImagePlaneWidth(frame.depth_m, *frame.camera, sw.image_plane_width_m);
  step(fmt::format("scene size and support plane ({} objects)", frame.objects.size()));
  // Stage 1 once: the VLM judges the shot angle from the extents the scene will have.
  CoarseScene coarse = EstimateFrameCoarseScene(frame, opt);
  if (r.conversation && sw.canonicalization) {
    step("VLM canonicalization");
    const ShotAngle angle = r.conversation->Canonicalize(coarse.scene_min_m, coarse.scene_max_m);
    if (!explicit_shot_angle_) coarse = ApplyShotAngle(coarse, angle, frame.depth_m, *frame.camera, opt.coarse);
  }
  const ReportingReconstructor reporting(*reconstructor_, frame, step);
  opt.reconstructor = &reporting;
  r.scene = ReconstructScene(frame, coarse, opt);
  if (r.conversation) {
    step("VLM context");
    r.conversation->UnderstandContext(r.scene);
  }
  return r;
}

std::shared_ptr<VlmPipeline> ScenePipeline::ResumeConversation(const fs::path& scene_dir, const Scene& scene,
                                                               const cv::Mat& bgr) const {
  if (!active_vlm_ || !HoldsVlmConversation(scene_dir)) return ContextConversation(scene, bgr, scene_dir.string());
  if (bgr.empty())
    throw Error(fmt::format("{}: the VLM needs the scene's image, but its frame folder '{}' does not load",
                            scene_dir.string(), scene.frame_dir));
  SavedConversation saved = ReadVlmConversation(scene_dir);
  return std::make_shared<VlmPipeline>(VlmPipeline::Resume(*active_vlm_, bgr, vlm_pipeline_options_,
                                                           std::move(saved.history), std::move(saved.context),
                                                           (scene_dir / "vlm_transcript.json").string()));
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
  r.conversation = ResumeConversation(path, r.scene, r.frame ? r.frame->rgb : cv::Mat());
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
  nlohmann::json d = {{"depth", models_.depth.spec},
          {"intrinsics", models_.intrinsics.spec},
          {"segmenter", models_.segmenter.spec},
          {"detector", models_.detector.spec},
          {"inpainter", models_.inpainter.spec},
          {"reconstructor", models_.reconstructor.spec},
          {"ablation", ToString(ablation_)},
          {"vlm", vlm_ ? vlm_->Name() : std::string("none")},
          {"seed", opt_.seed}};
  if (vlm_) {
    d["vlm_max_image_side"] = vlm_max_image_side_;
    d["vlm_reprompts"] = vlm_pipeline_options_.reprompts;
  }
  return d;
}

nlohmann::json SceneParameters(const PipelineOptions& o, const ScenePipeline& pipeline) {
  const auto& t = o.reconstruct.templates;
  return {{"backends", pipeline.Describe()},
          {"shot_angle", o.shot_angle ? ToString(*o.shot_angle) : ""},
          {"depth_lift", o.depth_lift},
          {"one_step", !o.two_step},
          {"icosphere_level", t.icosphere_level},
          {"template_weights", {t.weights.alpha, t.weights.beta, t.weights.gamma}},
          {"model_card", o.model_card},
          {"vlm_model", o.vlm ? o.vlm->model : ""},
          {"vlm_replay", o.vlm ? o.vlm->replay_dir : ""}};
}

void WriteContextFiles(const Scene& scene, const cv::Mat& rgb, const fs::path& dir) {
  WriteFileAtomic(dir / "context.txt", SpatialContextText(scene));
  if (!rgb.empty()) WriteRgb(dir / "axes.png", DrawObjectAxes(rgb, scene));
}

void WriteSceneResult(SceneResult& r, const fs::path& out, bool context_files) {
  if (r.steps) WriteTwoStepOutputs(*r.steps, out / "segmentation");
  if (!r.marks.empty()) {
    fs::create_directories(out / "segmentation" / "proposals");
    WriteRgb(out / "segmentation" / "marks.png", r.marks);
    for (const auto& [id, m] : r.proposal_masks)
      WriteMask(out / "segmentation" / "proposals" / fmt::format("obj_{}.png", id), m);
  }
  WriteSceneFolder(r.scene, out);
  if (context_files) WriteContextFiles(r.scene, r.frame ? r.frame->rgb : cv::Mat(), out);
  if (r.conversation) WriteVlmConversation(*r.conversation, out);
}

}  // namespace spatialpin

#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "spatialpin/models/models_config.h"
#include "spatialpin/pipeline/pipeline_options.h"
#include "spatialpin/scene/two_step_segmentation.h"
#include "spatialpin/models/vlm.h"
#include "spatialpin/models/registry.h"
#include "spatialpin/reason/ablation.h"
#include "spatialpin/reason/vlm_pipeline.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/perception.h"
#include "spatialpin/scene/reconstruct.h"
#include "spatialpin/models/backends/reconstructors.h"
#include "spatialpin/scene/scene.h"
#include "spatialpin/util/token_bucket.h"

namespace spatialpin {

// One frame through the pipeline.
struct SceneResult {
  std::optional<Frame> frame;  // after perception; nullopt for a scene folder whose frame is gone
  Scene scene;
  std::optional<TwoStepResult> steps;  // the two-step segmentation, when a segmenter ran
  // Objects found without boxes: the numbered outlines (what the VLM is shown
  // to name them) and each one's mask by id; empty otherwise.
  cv::Mat marks;
  std::map<int, cv::Mat> proposal_masks;
  // The VLM conversation after the context stage, when --vlm: ask it with Ask().
  std::shared_ptr<VlmPipeline> conversation;
};

// What the pipeline is working on, for progress lines: "perception",
// "VLM objects", "object 2/4: mug (id 3)", "VLM context", ...
using SceneProgress = std::function<void(const std::string& what)>;

// Resolves the options once (the config file, then each backend the options
// set; every backend built here, so a bad backend name or a missing model
// fails before anything is written), then turns frames into scenes.
// Reconstruct may run on several threads at once.
class ScenePipeline {
 public:
  explicit ScenePipeline(const PipelineOptions& options);
  ~ScenePipeline();

  // A frame folder: perception, the VLM's objects stage (descriptions become
  // the segmenter's text prompts), canonicalization (the shot angle sets the
  // world frame unless --shot-angle is given), the ablation's substitutions,
  // reconstruction, and the VLM's context stage.
  SceneResult Reconstruct(const std::filesystem::path& frame_dir) const;
  // The same, telling `progress` (may be null) each step and each object as
  // its reconstruction starts; called from the reconstructing thread.
  SceneResult Reconstruct(const std::filesystem::path& frame_dir, const SceneProgress& progress) const;
  // A frame already in memory (the Python module's arrays); the same stages.
  // `progress` may also stop the pipeline between stages and objects by
  // throwing (pipeline/cancelled.h).
  SceneResult Reconstruct(Frame frame, const SceneProgress& progress) const;

  // A `spatialpin scene` output folder (scene.json) read as it is — with the
  // VLM's context stage run on it when --vlm — or else a frame folder
  // reconstructed.
  SceneResult LoadOrReconstruct(const std::filesystem::path& path) const;

  // A conversation on a scene already built (a saved scene folder), its
  // context stage run; nullptr without a VLM. With a VLM, an empty `bgr` is
  // an error naming `where`.
  std::shared_ptr<VlmPipeline> ContextConversation(const Scene& scene, const cv::Mat& bgr,
                                                   const std::string& where) const;
  // The conversation a scene folder saved (WriteSceneResult) resumed, so
  // later stages see the objects and canonicalization turns too; a folder
  // without one gets ContextConversation. nullptr without a VLM.
  std::shared_ptr<VlmPipeline> ResumeConversation(const std::filesystem::path& scene_dir, const Scene& scene,
                                                  const cv::Mat& bgr) const;

  // From now on every VLM request first takes a token from `bucket` (shared
  // by every thread reconstructing through this pipeline; it must outlive
  // the pipeline). No effect without --vlm.
  void LimitVlmRate(TokenBucket& bucket);

  const Vlm* vlm() const { return active_vlm_; }
  // The options every conversation of this pipeline gets (ablation, reprompts).
  const VlmPipelineOptions& VlmConversationOptions() const { return vlm_pipeline_options_; }
  Ablation ablation() const { return ablation_; }
  nlohmann::json Describe() const;  // the effective configuration (no secrets)

 private:
  std::shared_ptr<VlmPipeline> StartConversation(const cv::Mat& bgr) const;

  ReconstructOptions opt_;
  bool explicit_shot_angle_ = false;
  ModelsConfig models_;
  std::unique_ptr<Perception> perception_;
  std::unique_ptr<Reconstructor> reconstructor_;
  Ablation ablation_ = Ablation::kNone;
  std::unique_ptr<Vlm> vlm_;
  std::unique_ptr<Vlm> rate_limited_vlm_;  // vlm_ behind the bucket, after LimitVlmRate
  const Vlm* active_vlm_ = nullptr;        // the one conversations use
  int vlm_max_image_side_ = 0;
  VlmPipelineOptions vlm_pipeline_options_;
};

// What changes a scene besides the frame and the config file: the backends
// (Describe) and the scene options. run's scene-stage manifest and batch's
// per-frame inputs.json compare it to decide whether earlier outputs hold.
nlohmann::json SceneParameters(const PipelineOptions& options, const ScenePipeline& pipeline);

// The context stage's files: context.txt (the spatial-context text the VLM
// reads) and axes.png (the image with each object's axes; none without one).
void WriteContextFiles(const Scene& scene, const cv::Mat& rgb, const std::filesystem::path& dir);

// Writes what `spatialpin scene` writes: segmentation/ (the two-step steps),
// the scene folder (scene.json, meshes/, scene.glb), with `context_files` the
// context files above, and with the VLM its conversation (vlm_conversation.h:
// vlm_transcript.json, vlm_images/, vlm_context.txt).
void WriteSceneResult(SceneResult& result, const std::filesystem::path& out, bool context_files = true);

}  // namespace spatialpin

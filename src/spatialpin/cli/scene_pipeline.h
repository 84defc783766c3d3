#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "spatialpin/eval/batch/token_bucket.h"
#include "spatialpin/models/models_config.h"
#include "spatialpin/models/two_step_segmentation.h"
#include "spatialpin/models/vlm.h"
#include "spatialpin/models/vlm_factory.h"
#include "spatialpin/reason/ablation.h"
#include "spatialpin/reason/vlm_pipeline.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/perception.h"
#include "spatialpin/scene/reconstruct.h"
#include "spatialpin/scene/reconstructors.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin::cli {

// The flags of `spatialpin scene`, shared by every command that turns a frame
// into a scene (scene, ask, compare, eval vqa, run, batch, serve).
struct SceneFlags {
  std::string shot_angle;
  bool depth_lift = false;
  ReconstructOptions opt;
  std::string config, depth, intrinsics, model_card, segmenter, detector, inpainter, reconstructor;
  bool one_step = false;
  std::string ablation = "none";
  bool vlm = false;  // run the VLM's progressive prompting (objects, canonicalization, context)
  VlmOptions vlm_options;
};

// Adds the reconstruction, perception and ablation flags; with `with_vlm`
// also --vlm and the --vlm-* connection flags.
void AddSceneFlags(CLI::App* cmd, SceneFlags* flags, bool with_vlm = true);

// One frame through the pipeline.
struct SceneResult {
  std::optional<Frame> frame;  // after perception; nullopt for a scene folder whose frame is gone
  Scene scene;
  std::optional<TwoStepResult> steps;  // the two-step segmentation, when a segmenter ran
  // The VLM conversation after the context stage, when --vlm: ask it with Ask().
  std::shared_ptr<VlmPipeline> conversation;
};

// What the pipeline is working on, for progress lines: "perception",
// "VLM objects", "object 2/4: mug (id 3)", "VLM context", ...
using SceneProgress = std::function<void(const std::string& what)>;

// Resolves the flags once (config file, then the flags given on `cmd`;
// backends built here, so a bad backend name fails before anything runs),
// then turns frames into scenes. Reconstruct may run on several threads.
class ScenePipeline {
 public:
  ScenePipeline(const SceneFlags& flags, const CLI::App& cmd);

  // A frame folder: perception, the VLM's objects stage (descriptions become
  // the segmenter's text prompts), canonicalization (the shot angle sets the
  // world frame unless --shot-angle is given), the ablation's substitutions,
  // reconstruction, and the VLM's context stage.
  SceneResult Reconstruct(const std::filesystem::path& frame_dir) const;
  // The same, telling `progress` (may be null) each step and each object as
  // its reconstruction starts; called from the reconstructing thread.
  SceneResult Reconstruct(const std::filesystem::path& frame_dir, const SceneProgress& progress) const;

  // A `spatialpin scene` output folder (scene.json) read as it is — with the
  // VLM's context stage run on it when --vlm — or else a frame folder
  // reconstructed.
  SceneResult LoadOrReconstruct(const std::filesystem::path& path) const;

  // A conversation on a scene already built (a saved scene folder), its
  // context stage run; nullptr without a VLM. With a VLM, an empty `bgr` is
  // an error naming `where`.
  std::shared_ptr<VlmPipeline> ContextConversation(const Scene& scene, const cv::Mat& bgr,
                                                   const std::string& where) const;

  // From now on every VLM request first takes a token from `bucket` (shared
  // by every thread reconstructing through this pipeline; it must outlive
  // the pipeline). No effect without --vlm.
  void LimitVlmRate(batch::TokenBucket& bucket);

  const Vlm* vlm() const { return active_vlm_; }
  Ablation ablation() const { return ablation_; }
  nlohmann::json Describe() const;  // the effective configuration (no secrets)

 private:
  std::shared_ptr<VlmPipeline> StartConversation(const cv::Mat& bgr) const;

  ReconstructOptions opt_;
  bool explicit_shot_angle_ = false;
  ModelsConfig models_;
  PerceptionOptions perception_;
  std::unique_ptr<Reconstructor> reconstructor_;
  Ablation ablation_ = Ablation::kNone;
  std::unique_ptr<Vlm> vlm_;
  std::unique_ptr<Vlm> rate_limited_vlm_;  // vlm_ behind the bucket, after LimitVlmRate
  const Vlm* active_vlm_ = nullptr;        // the one conversations use
  VlmPipelineOptions vlm_pipeline_options_;
};

// Writes what `spatialpin scene` writes: segmentation/ (the two-step steps),
// scene.json, context.txt, axes.png, meshes/, scene.glb, and with the VLM
// vlm_context.txt (the context paragraph) and vlm_transcript.json.
void WriteSceneResult(SceneResult& result, const std::filesystem::path& out);

}  // namespace spatialpin::cli

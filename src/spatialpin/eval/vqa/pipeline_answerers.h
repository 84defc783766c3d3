#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "spatialpin/eval/vqa/vqa_runner.h"
#include "spatialpin/models/vlm.h"
#include "spatialpin/pipeline/scene_pipeline.h"

namespace spatialpin::vqa {

// A benchmark's scenes from one pipeline, with each frame's VLM conversation
// kept for the `vlm` answerer: what `eval vqa` and spatialpin.eval_vqa share.
// Thread-safe: RunVqa calls it from its jobs.
class PipelineScenes {
 public:
  // `baseline_vlm` answers for `vlm-only` (the pipeline itself then needs no
  // VLM); null: the pipeline's. Both must outlive this.
  explicit PipelineScenes(const ScenePipeline& pipeline, const Vlm* baseline_vlm = nullptr)
      : pipeline_(pipeline), baseline_vlm_(baseline_vlm ? baseline_vlm : pipeline.vlm()) {}

  // The SceneProvider: reconstructs the frame (or reads a scene folder).
  Scene operator()(const std::filesystem::path& frame);

  // The answerer `--answerer NAME` names, for one- and two-image questions:
  //   geometric  the direct-3D baseline, from the scenes alone;
  //   vlm        the VLM with SpatialPIN: a one-image question in its frame's
  //              conversation (after the progressive prompting), a two-image
  //              one with both images, both contexts and the camera change;
  //   vlm-only   the VLM alone: the image(s) and the question.
  // Throws spatialpin::Error for another name, or a VLM answerer without the
  // VLM it needs. The answerer refers to this object, which must outlive it.
  Answerer Named(const std::string& name);

 private:
  struct Conversation {
    std::mutex mutex;  // one question at a time per conversation
    std::shared_ptr<VlmPipeline> pipeline;
  };
  // The frame's input image: the frame folder's, or that of a scene folder's frame_dir.
  static cv::Mat FrameImage(const std::filesystem::path& frame, const Scene& scene);

  const ScenePipeline& pipeline_;
  const Vlm* baseline_vlm_;
  std::mutex mutex_;
  std::map<std::filesystem::path, std::unique_ptr<Conversation>> conversations_;
};

}  // namespace spatialpin::vqa

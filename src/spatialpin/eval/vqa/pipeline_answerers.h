#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "spatialpin/eval/vqa/vqa_runner.h"
#include "spatialpin/pipeline/scene_pipeline.h"

namespace spatialpin::vqa {

// A benchmark's scenes from one pipeline, with each frame's VLM conversation
// kept for the `vlm` answerer: what `eval vqa` and spatialpin.eval_vqa share.
// Thread-safe: RunVqa calls it from its jobs.
class PipelineScenes {
 public:
  explicit PipelineScenes(const ScenePipeline& pipeline) : pipeline_(pipeline) {}

  // The SceneProvider: reconstructs the frame (or reads a scene folder).
  Scene operator()(const std::filesystem::path& frame);

  // The answerer `--answerer NAME` names: "geometric" (the direct-3D
  // baseline) or "vlm" (the question put to its frame's conversation; the
  // pipeline must have a VLM). Throws spatialpin::Error naming `name`
  // otherwise. The answerer refers to this object, which must outlive it.
  Answerer Named(const std::string& name);

 private:
  struct Conversation {
    std::mutex mutex;  // one question at a time per conversation
    std::shared_ptr<VlmPipeline> pipeline;
  };
  const ScenePipeline& pipeline_;
  std::mutex mutex_;
  std::map<std::filesystem::path, std::unique_ptr<Conversation>> conversations_;
};

}  // namespace spatialpin::vqa

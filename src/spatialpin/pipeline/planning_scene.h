#pragma once

#include <filesystem>
#include <memory>

#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/plan/plan_outputs.h"

namespace spatialpin {

// The scene a planning command (tasks, stack) works in, with the VLM
// conversation when the pipeline has a VLM.
struct PlanningScene {
  SceneFolder folder;  // meshes and input image for planning and the video
  std::shared_ptr<VlmPipeline> conversation;  // after the context stage; nullptr without a VLM
};

// `input` as it is when it is a scene folder (scene.json), else the frame
// folder reconstructed and written to `out`/scene, which is then read back
// the same way, so both inputs plan on the same saved meshes. The scene is
// read once either way.
PlanningScene LoadPlanningScene(const ScenePipeline& pipeline, const std::filesystem::path& input,
                                const std::filesystem::path& out);

}  // namespace spatialpin

#include "spatialpin/pipeline/planning_scene.h"

namespace spatialpin {

PlanningScene LoadPlanningScene(const ScenePipeline& pipeline, const std::filesystem::path& input,
                                const std::filesystem::path& out) {
  PlanningScene s;
  if (std::filesystem::exists(input / "scene.json")) {
    s.folder = LoadSceneFolder(input);
    s.conversation = pipeline.ContextConversation(s.folder.scene, s.folder.rgb, input.string());
    return s;
  }
  SceneResult result = pipeline.Reconstruct(input);
  WriteSceneResult(result, out / "scene");
  s.folder = LoadSceneFolder(out / "scene");
  s.conversation = result.conversation;
  return s;
}

}  // namespace spatialpin

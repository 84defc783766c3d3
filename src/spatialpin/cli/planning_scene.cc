#include "spatialpin/cli/planning_scene.h"

namespace spatialpin::cli {

PlanningScene LoadPlanningScene(const ScenePipeline& pipeline, const std::filesystem::path& input,
                                const std::filesystem::path& out) {
  const bool saved_scene = std::filesystem::exists(input / "scene.json");
  PlanningScene s{pipeline.LoadOrReconstruct(input), {}};
  std::filesystem::path scene_dir = input;
  if (!saved_scene) {
    scene_dir = out / "scene";
    WriteSceneResult(s.result, scene_dir);
  }
  s.folder = LoadSceneFolder(scene_dir);
  return s;
}

}  // namespace spatialpin::cli

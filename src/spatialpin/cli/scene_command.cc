#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/scene/scene_json.h"

namespace spatialpin::cli {

void RegisterSceneCommand(CLI::App& app) {
  struct Args {
    std::string frame, out;
    bool json = false, force = false;
    SceneFlags flags;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "scene", "Reconstruct a frame folder as a metric 3D scene: scene.json, context.txt, axes.png, meshes/, scene.glb");
  cmd->add_option("frame", a->frame, "Frame folder (rgb, depth, camera.json, masks/, optional meshes/)")->required();
  cmd->add_option("-o,--out", a->out, "Output folder")->required();
  AddSceneFlags(cmd, &a->flags);
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  cmd->add_flag("--json", a->json, "Print the scene as JSON");
  cmd->callback([a, cmd] {
    const ScenePipeline pipeline(ToPipelineOptions(a->flags, *cmd));
    SceneResult result = pipeline.Reconstruct(a->frame);
    PrepareOutputDir(a->out, "scene.json", a->force, a->frame);
    WriteSceneResult(result, a->out);
    const Scene& scene = result.scene;
    int ok = 0;
    for (const auto& o : scene.objects) ok += o.ok;
    if (a->json) {
      std::printf("%s\n", SceneToJson(scene).dump(2).c_str());
    } else {
      std::printf("scene: %d of %zu objects reconstructed (frame: %s)\n", ok, scene.objects.size(),
                  scene.frame_source.c_str());
      for (const auto& o : scene.objects)
        if (!o.ok) std::printf("  object %d (%s) failed: %s\n", o.id, o.name.c_str(), o.failure_reason.c_str());
      std::printf("wrote %s/{scene.json,context.txt,axes.png,scene.glb,meshes/}%s\n", a->out.c_str(),
                  result.conversation ? " and vlm_context.txt, vlm_transcript.json" : "");
    }
  });
}

}  // namespace spatialpin::cli

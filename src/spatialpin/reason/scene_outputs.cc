#include "spatialpin/reason/scene_outputs.h"

#include <fmt/format.h>

#include "spatialpin/image/file_bytes.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/mesh/glb_writer.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/scene/axes_overlay.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

Sim3 GltfFromWorld() {
  return Sim3(1.0, Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())), Eigen::Vector3d::Zero());
}

void WriteSceneOutputs(Scene& scene, const cv::Mat& rgb, const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir / "meshes");
  GlbScene glb;
  for (SceneObject& o : scene.objects) {
    if (!o.ok || o.mesh_world.empty()) continue;
    o.mesh_path = fmt::format("meshes/obj_{}.ply", o.id);
    WritePly(out_dir / o.mesh_path, o.mesh_world);
    glb.Add(fmt::format("obj_{}_{}", o.id, o.name), o.mesh_world, GltfFromWorld());
  }
  if (!glb.nodes.empty()) WriteGlb(out_dir / "scene.glb", glb);
  WriteSceneJson(scene, out_dir / "scene.json");
  const std::string context = SpatialContextText(scene);
  WriteFileAtomic(out_dir / "context.txt", context);
  WriteRgb(out_dir / "axes.png", DrawObjectAxes(rgb, scene));
}

}  // namespace spatialpin

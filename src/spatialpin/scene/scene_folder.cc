#include "spatialpin/scene/scene_folder.h"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "spatialpin/image/image_io.h"
#include "spatialpin/mesh/glb_writer.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

namespace fs = std::filesystem;

Scene ReadSceneFolder(const fs::path& dir) {
  Scene scene = ReadSceneJson(dir / "scene.json");
  for (auto& o : scene.objects) {
    if (!o.ok || o.mesh_path.empty()) continue;
    const fs::path mesh = dir / o.mesh_path;
    if (fs::exists(mesh)) o.mesh_world = ReadMesh(mesh, MeshUnits::kMetres);
  }
  return scene;
}

SceneFolder LoadSceneFolder(const fs::path& dir) {
  SceneFolder f;
  f.dir = dir;
  f.scene = ReadSceneFolder(dir);
  for (const SceneObject& o : f.scene.objects) {
    if (!o.ok) continue;
    if (o.mesh_path.empty())
      throw Error(fmt::format("{}: object {} is ok but names no mesh path", (dir / "scene.json").string(), o.id));
    if (o.mesh_world.empty())
      throw Error(fmt::format("{}: object {}'s mesh is missing or empty", (dir / o.mesh_path).string(), o.id));
  }
  if (f.scene.frame_dir.empty()) return f;
  for (const fs::path& base : {fs::path(f.scene.frame_dir), dir / f.scene.frame_dir}) {
    if (!fs::is_directory(base)) continue;
    if (const fs::path image = FindFrameImage(base); !image.empty()) {
      f.rgb = ReadRgb(image);
      f.frame = base;
      break;
    }
  }
  return f;
}

void WriteSceneFolder(Scene& scene, const fs::path& dir) {
  fs::create_directories(dir / "meshes");
  std::set<fs::path> written;
  for (SceneObject& o : scene.objects) {
    if (!o.ok || o.mesh_world.empty()) continue;
    o.mesh_path = fmt::format("meshes/obj_{}.ply", o.id);
    WritePly(dir / o.mesh_path, o.mesh_world);
    written.insert(dir / o.mesh_path);
  }
  // An earlier scene's meshes would sit beside this one's as if they were its
  // own. Only names we write (obj_<digits>.ply) are removed: anything else in
  // meshes/ is the user's.
  for (const auto& e : fs::directory_iterator(dir / "meshes")) {
    const std::string name = e.path().filename().string();
    const bool ours = name.size() > 8 && name.starts_with("obj_") && name.ends_with(".ply") &&
                      std::all_of(name.begin() + 4, name.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
    if (ours && e.is_regular_file() && !written.count(e.path())) fs::remove(e.path());
  }
  if (!WriteSceneGlb(scene, dir / "scene.glb")) fs::remove(dir / "scene.glb");
  WriteSceneJson(scene, dir / "scene.json");
}

bool WriteSceneGlb(const Scene& scene, const fs::path& path) {
  GlbScene glb;
  for (const SceneObject& o : scene.objects)
    if (o.ok && !o.mesh_world.empty()) glb.Add(fmt::format("obj_{}_{}", o.id, o.name), o.mesh_world, GltfFromWorld());
  if (glb.nodes.empty()) return false;
  WriteGlb(path, glb);
  return true;
}

}  // namespace spatialpin

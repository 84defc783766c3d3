#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/scene/scene.h"

namespace spatialpin {

// A scene folder; this file is its only reader and writer:
//   scene.json           the scene (schema spatialpin-scene/1)
//   meshes/obj_<id>.ply  placed world-frame meshes of the ok objects
//   scene.glb            all placed meshes, in glTF's y-up convention
// (`spatialpin scene` adds the context stage's files beside them:
// pipeline/scene_pipeline.h.)
struct SceneFolder {
  std::filesystem::path dir;
  Scene scene;
  cv::Mat rgb;                  // BGR; empty when the frame's image is gone
  std::filesystem::path frame;  // the frame folder rgb came from (empty without rgb)
};

// scene.json with each ok object's mesh loaded into mesh_world (left empty
// when its file is gone). Throws naming the file for a missing or bad
// scene.json or an unreadable mesh.
Scene ReadSceneFolder(const std::filesystem::path& dir);

// ReadSceneFolder, every ok object's mesh required (planning and rendering
// need them), and the input image of its frame folder: frame_dir as written,
// else relative to the scene folder.
SceneFolder LoadSceneFolder(const std::filesystem::path& dir);

// Writes the folder. Sets each ok object's mesh_path (relative to `dir`)
// before writing scene.json; removes meshes/obj_<id>.ply files left by an
// earlier scene that this one does not have. Every file is written
// atomically.
void WriteSceneFolder(Scene& scene, const std::filesystem::path& dir);

// scene.glb alone: every ok object's placed mesh in glTF's y-up convention.
// Writes nothing and returns false when no object has a mesh.
bool WriteSceneGlb(const Scene& scene, const std::filesystem::path& path);

}  // namespace spatialpin

#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

#include "spatialpin/scene/scene.h"

namespace spatialpin {

// Writes what `spatialpin scene` produces into `out_dir`:
//   scene.json     the scene (schema spatialpin-scene/1)
//   context.txt    the spatial-context paragraph the VLM reads
//   axes.png       the input image with each object's axes and index
//   meshes/obj_<id>.ply  placed world-frame meshes of the ok objects
//   scene.glb      all placed meshes, converted to glTF's y-up convention
// Sets each ok object's mesh_path (relative to out_dir) before writing
// scene.json. Every file is written atomically.
void WriteSceneOutputs(Scene& scene, const cv::Mat& rgb, const std::filesystem::path& out_dir);

// The rotation taking our z-up world to glTF's y-up frame: (x, y, z) -> (x, z, -y).
Sim3 GltfFromWorld();

}  // namespace spatialpin

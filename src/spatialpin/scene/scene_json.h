#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "spatialpin/scene/scene.h"

namespace spatialpin {

// scene.json, schema "spatialpin-scene/1". Lengths are metres and angles
// radians; fields ending in _deg (tilt_deg, fov_v_deg, inplane_deg) repeat an
// angle in degrees for people and are ignored on reading. Redundant views of a
// pose (world_from_object's center_m and axes, world_from_camera's quaternion
// and translation) are written for readers but the 4x4 "matrix" is what is read.
//
// {
//  "schema": "spatialpin-scene/1",
//  "frame_dir": "...",
//  "camera": {"K": 3x3, "width", "height", "fov_v_deg"},
//  "world_from_camera": {"matrix": 4x4, "quaternion_wxyz": [w,x,y,z], "translation_m": [x,y,z]},
//  "frame_source": "support-plane" | "shot-angle:<angle>" | "gravity",
//  "support_plane": null | {"up_camera", "offset_camera_m", "height_world_m", "inliers"},
//  "scene_size_m": {"size": [W, D, H], "min": [x,y,z], "max": [x,y,z]},
//  "objects": [{
//    "id", "name", "description", "status": "ok" | "failed", "reason",
//    "center_m", "world_from_object": 4x4, "axes": {"x", "y", "z"} (world unit vectors),
//    "size_m": [W, D, H], "tilt_rad", "tilt_deg",
//    "mesh": {"source", "path"},
//    "template_match": {"used", "view_index", "view_direction", "inplane_rad", "inplane_deg", "score", "views_scored"},
//    "scale": {"ratio", "iterations"},
//    "mask_center_px": [u, v], "placement_depth_m"}]
// }
// A failed object needs only id, name and status; its other fields are
// optional on reading (defaults of SceneObject).
nlohmann::json SceneToJson(const Scene& scene);
// `what` names the source (the file) in every error, along with the field.
Scene SceneFromJson(const nlohmann::json& j, const std::string& what);

void WriteSceneJson(const Scene& scene, const std::filesystem::path& path);  // atomic
Scene ReadSceneJson(const std::filesystem::path& path);

}  // namespace spatialpin

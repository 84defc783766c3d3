#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"

namespace spatialpin {

// An object the frame folder names (objects.json).
struct FrameObject {
  int id = 0;
  std::string name;
  std::string description;
  std::optional<cv::Rect> box;  // 2D box in pixels, when given
};

// One image and what came with it: the "frame folder" every stage reads.
//   rgb.png | rgb.jpg                 required (exactly one)
//   depth.png (16-bit, units of camera.json's depth_scale_m, default 0.001 m)
//     | depth.tiff (float32 metres)   optional
//   camera.json  {"K": [[..],[..],[..]] | "fov_v_deg": f, "width", "height", "depth_scale_m"}
//                width and height must be the rgb's
//   objects.json [{"id", "name", "description", "box": [x, y, w, h]}]
//                only "id" (a non-negative integer) is required
//   masks/obj_<id>.png (binary, any nonzero = inside) | masks/index.png (pixel value = id + 1)
//   masks_amodal/obj_<id>.png         optional occlusion-free masks (synthetic ground truth)
//   meshes/obj_<id>.{ply,obj,glb}     recorded, not loaded
// An id with a mask or mesh but no entry in objects.json becomes an object
// named "object <id>".
struct Frame {
  std::filesystem::path dir;
  cv::Mat rgb;                           // CV_8UC3, BGR (OpenCV order)
  cv::Mat depth_m;                       // CV_32F metres, 0 = invalid; empty when the folder has none
  std::optional<PinholeCamera> camera;   // from camera.json; nullopt when absent
  std::vector<FrameObject> objects;      // from objects.json, or one per mask when absent
  std::map<int, cv::Mat> masks;          // id -> CV_8U 0/255 visible mask, same size as rgb
  std::map<int, cv::Mat> amodal_masks;   // id -> CV_8U 0/255 occlusion-free mask, when known
  std::map<int, std::filesystem::path> mesh_paths;  // id -> mesh file
  std::map<int, std::string> mask_errors;  // id -> why perception found no mask (not read or written)
};

// Reads and validates a frame folder. Throws spatialpin::Error naming the
// file and the problem: missing rgb, unreadable or corrupt files, sizes that
// disagree with the image, K inconsistent with the image size, depth with no
// finite positive value. NaN/inf/negative depth pixels become 0 (invalid).
Frame LoadFrame(const std::filesystem::path& dir);

// A frame folder's image: rgb.png, rgb.jpg or rgb.jpeg (the names LoadFrame
// reads); empty when it holds none. Throws when it holds two.
std::filesystem::path FindFrameImage(const std::filesystem::path& dir);

// The files of a frame folder that LoadFrame reads, relative to `dir`, sorted:
// the image, depth, camera.json, objects.json and masks/, masks_amodal/ and
// meshes/ files named by the layout above. Nothing else in the folder (a
// copy of the frame needs these and only these).
std::vector<std::filesystem::path> FrameFiles(const std::filesystem::path& dir);

// Writes a frame folder: rgb.png (last, so a folder cut short by a killed run
// has no image and fails to load rather than loading half), depth.png
// (16-bit, units of depth_scale_m), camera.json (K, fov_v_deg, width, height,
// depth_scale_m), objects.json, masks/ and masks_amodal/obj_<id>.png, and
// meshes/obj_<id>.<ext> copied from mesh_paths (a path that already is that
// destination is left for the caller to write). Each file is replaced
// atomically. Throws spatialpin::Error naming the file for parts whose size
// disagrees with the rgb, depth beyond the 16-bit range, depth without a
// camera at a scale other than 0.001 (the scale would be lost), and when the
// folder already holds frame files this frame would not replace (they would
// mix two frames on loading).
void WriteFrame(const Frame& frame, const std::filesystem::path& dir, double depth_scale_m = 0.001);

}  // namespace spatialpin

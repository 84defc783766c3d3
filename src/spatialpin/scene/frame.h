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
//   rgb.png | rgb.jpg                 required
//   depth.png (16-bit) | depth.tiff (float32 metres)   optional
//   camera.json  {"K": [[..],[..],[..]] | "fov_v_deg": f, "width", "height", "depth_scale_m"}
//   objects.json [{"id", "name", "description", "box": [x, y, w, h]}]
//   masks/obj_<id>.png (binary) | masks/index.png (pixel value = id + 1)
//   meshes/obj_<id>.{ply,obj,glb}
struct Frame {
  std::filesystem::path dir;
  cv::Mat rgb;                           // CV_8UC3, BGR (OpenCV order)
  cv::Mat depth_m;                       // CV_32F metres, 0 = invalid; empty when the folder has none
  std::optional<PinholeCamera> camera;   // from camera.json; nullopt when absent
  std::vector<FrameObject> objects;      // from objects.json, or one per mask when absent
  std::map<int, cv::Mat> masks;          // id -> CV_8U 0/255, same size as rgb
  std::map<int, std::filesystem::path> mesh_paths;  // id -> mesh file
};

// Reads and validates a frame folder. Throws spatialpin::Error naming the
// file and the problem: missing rgb, unreadable or corrupt files, sizes that
// disagree with the image, K inconsistent with the image size, depth with no
// finite positive value. NaN/inf/negative depth pixels become 0 (invalid).
Frame LoadFrame(const std::filesystem::path& dir);

// Writes a frame folder (16-bit PNG depth with the given scale). Never
// overwrites a different existing folder's files silently: the caller picks
// an empty or own output directory.
void WriteFrame(const Frame& frame, const std::filesystem::path& dir, double depth_scale_m = 0.001);

}  // namespace spatialpin

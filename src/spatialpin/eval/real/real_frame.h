#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/scene/frame.h"

namespace spatialpin::real {

// One frame of a real dataset turned into a frame folder plus its ground
// truth. The gt.json uses the synth generator's field names (scene_eval reads
// it as it reads a synth gt.json) under its own schema name:
// {
//   "schema": "spatialpin-real-gt/1", "scene": name, "source": "...", "notes": [..],
//   "camera": {"K": 3x3, "width", "height"},
//   "gravity": {"up_camera": [..], "source": "..."},           // when known
//   "world_from_camera": {"matrix": 4x4},                      // gravity-aligned, when gravity is known
//   "objects": [{"id", "name", "shape": "box", "confidence": "exact" | "derived",
//                "center_camera", "camera_from_object": 4x4, "size_m": [..] (along the object's x, y, z),
//                "axes": {"x", "y", "z"} + "tilt_from_vertical_deg" (world, when gravity is known)}]
// }
struct GtBox {
  int id = 0;
  std::string name;
  Rigid3 camera_from_box;  // origin at the box centre, axes along its edges
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  std::string confidence = "exact";
  std::string note;
};

struct ImportedFrame {
  std::string name;  // folder name under the output folder
  Frame frame;       // dir is ignored
  double depth_scale_m = 0.001;
  std::string source;  // dataset and files, for the gt.json
  std::vector<std::string> notes;
  std::optional<Eigen::Vector3d> up_camera;  // unit gravity-up in camera coordinates
  std::string up_source;
  std::vector<GtBox> boxes;
};

// The gt.json document described above.
nlohmann::json GroundTruthJson(const ImportedFrame& f);

// Writes out_dir/<name>/ (WriteFrame, then gt.json) for every frame.
void WriteImportedFrames(const std::vector<ImportedFrame>& frames, const std::filesystem::path& out_dir);

}  // namespace spatialpin::real

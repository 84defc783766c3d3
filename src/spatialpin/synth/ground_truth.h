#pragma once

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "spatialpin/synth/scene_render.h"
#include "spatialpin/synth/synth_scene.h"

namespace spatialpin::synth {

inline constexpr const char* kGroundTruthSchema = "spatialpin-synth-gt/1";

// What the generator knows about one object, from its own parameters (the
// exact analytic box of the placed primitive) and the exact render.
struct ObjectTruth {
  int id = 0;
  Eigen::Vector3d center_world = Eigen::Vector3d::Zero();  // OBB centre
  Eigen::Matrix3d axes_world = Eigen::Matrix3d::Identity(); // columns: local x, y, z (DESIGN.md's axis rule)
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();         // W, D, H along those axes
  double tilt_rad = 0;           // local z (assigned) vs world up
  double volume_m3 = 0;          // of the rendered mesh
  double top_height_m = 0;       // highest point above the table
  double bottom_height_m = 0;    // lowest point above the table (0 when resting)
  int visible_px = 0, amodal_px = 0;
  double visible_fraction = 0;   // visible / amodal area
  std::vector<int> occluded_by;  // ids of objects covering part of its amodal mask
  cv::Rect box;                  // bounding box of the visible mask
  std::string description;       // "a red mug standing upright"
};

std::vector<ObjectTruth> ComputeTruth(const SynthScene& scene, const SceneRender& exact);

// The gt.json document (schema in ground_truth.cc). `options` records the
// realism knobs the written layers went through.
nlohmann::json GroundTruthJson(const SynthScene& scene, const std::vector<ObjectTruth>& truth,
                               const SynthOptions& options, uint64_t seed);


}  // namespace spatialpin::synth

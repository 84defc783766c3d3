#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "spatialpin/scene/scene.h"

namespace spatialpin {

// Scores reconstructed scenes (scene.json) against ground truth, object by
// object (matched by id), in the CAMERA frame so that a world-frame choice
// (shot angle, fitted plane) does not count as an error:
//   prediction: camera_from_object = inverse(world_from_camera) * world_from_object.
//
// Per matched ok object:
//   center_err_m    |c_pred - c_gt| (OBB centres, camera frame).
//   size_rel_err    |pred - gt| / gt per axis after sorting both size triples
//                   in decreasing order (so an axis relabelling is not a size
//                   error); size_rel_err_mean is their mean.
//   axis_err_deg    orientation of the box axes as unlabelled lines: the
//                   smallest rotation angle between R_gt and R_pred * P over
//                   the 24 proper rotations P that permute and sign the axes.
//                   A box whose axes are relabelled scores 0; one turned 10
//                   degrees about any axis scores 10. Sizes play no part (they
//                   are scored above). For "cylinder", "cone" and "mug" only the
//                   symmetry axis (the ground truth's canonical local z, the
//                   upright shape's up axis) is scored: the angle between it
//                   and the closest predicted axis line. Skipped for "sphere"
//                   and when the ground truth has no rotation.
//   tilt_err_deg    |pred tilt - gt tilt_from_vertical_deg| (each against its
//                   own up); skipped for spheres or when the GT has no tilt.
// Objects whose prediction is "failed" count as failed, GT objects absent from
// the prediction (or whose scene has no prediction) as missing, predicted ids
// absent from the GT as extra.
//
// Ground truth, read tolerantly (documented in scene_eval.cc): the synth
// gt.json ("spatialpin-synth-gt/1") and any JSON with "objects" holding "id",
// "size_m", and a pose as "camera_from_object" (4x4), or "world_from_object"
// with a top-level "world_from_camera", or "center_camera" (+ optional world
// "axes" with "world_from_camera").
struct GtObject {
  int id = 0;
  std::string name;
  std::string shape = "box";
  Eigen::Vector3d center_camera = Eigen::Vector3d::Zero();
  std::optional<Eigen::Matrix3d> camera_from_object_rotation;  // columns: GT local axes in camera coordinates
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  std::optional<double> tilt_deg;
};

struct GtScene {
  std::string name;
  std::vector<GtObject> objects;
};

GtScene GroundTruthFromJson(const nlohmann::json& j, const std::string& what);
GtScene ReadGroundTruth(const std::filesystem::path& path);

struct ObjectEval {
  std::string scene;
  int id = 0;
  std::string name;
  std::string shape;
  std::string status;  // "ok", "failed", "missing"
  std::string reason;  // failure reason, or why it is missing
  double center_err_m = 0;
  Eigen::Vector3d size_rel_err = Eigen::Vector3d::Zero();  // by decreasing extent
  double size_rel_err_mean = 0;
  std::optional<double> axis_err_deg;
  std::optional<double> tilt_err_deg;
};

// Median and 90th percentile (linear interpolation between order statistics,
// numpy's default) and mean of a sample; count 0 leaves them 0.
struct Stat {
  int count = 0;
  double median = 0, p90 = 0, mean = 0;
};
Stat Summarize(std::vector<double> values);

struct SceneEvalReport {
  std::vector<std::string> scenes;
  std::vector<std::string> scenes_without_prediction;
  std::vector<ObjectEval> objects;
  int gt_objects = 0, ok = 0, failed = 0, missing = 0, extra = 0;
  Stat center_err_m, size_rel_err, axis_err_deg, tilt_err_deg;  // pooled over ok objects (size: all 3 axes)
};

// Axis error as defined above; nullopt for spheres.
std::optional<double> AxisErrorDeg(const Eigen::Matrix3d& gt_rotation, const Eigen::Matrix3d& pred_rotation,
                                   const std::string& shape);

// One scene; `pred` null when the scene has no prediction. Adds to `report`.
void EvaluateScene(const GtScene& gt, const Scene* pred, SceneEvalReport& report);
// Recomputes the counts and pooled statistics from report.objects.
void Finalize(SceneEvalReport& report);

// gt.json / scene.json path pairs; a missing scene.json makes its objects
// missing, a malformed one is an error.
SceneEvalReport EvaluateScenePairs(const std::vector<std::pair<std::filesystem::path, std::filesystem::path>>& pairs);
// Every subfolder S of gt_dir holding gt.json, sorted by name, paired with
// pred_dir/S/scene.json. Throws when gt_dir holds none.
std::vector<std::pair<std::filesystem::path, std::filesystem::path>> PairSceneDirs(
    const std::filesystem::path& gt_dir, const std::filesystem::path& pred_dir);

nlohmann::json ReportToJson(const SceneEvalReport& report);  // schema "spatialpin-scene-eval/1"
std::string ReportToText(const SceneEvalReport& report);     // per-object table + summary

}  // namespace spatialpin

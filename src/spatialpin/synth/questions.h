#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "spatialpin/synth/ground_truth.h"
#include "spatialpin/synth/synth_scene.h"

namespace spatialpin::synth {

// Margins below which a qualitative question is not asked (the answer would
// hinge on a few millimetres or degrees).
inline constexpr double kPositionMarginM = 0.03;   // left/right, front/behind, above/below, taller, wider
inline constexpr double kVolumeRatioMargin = 1.2;  // bigger/smaller
inline constexpr double kAngleMarginDeg = 10.0;    // more tilted
inline constexpr double kTiltedDeg = 15.0;         // "tilted" means more than this from vertical
inline constexpr double kUprightBelowDeg = 5.0;    // ask "is tilted" only below this ...
inline constexpr double kTiltedAboveDeg = 20.0;    // ... or above this

// What the question templates need to know of one object, from any ground
// truth (a synth scene's, or a real frame's gt.json: eval/real/real_qa.h), in
// a gravity-aligned world frame (x right, y away from the camera, z up).
struct QaObject {
  int id = 0;
  std::string name;  // questions call it "the <name>"
  Eigen::Vector3d center_world = Eigen::Vector3d::Zero();    // OBB centre
  Eigen::Matrix3d axes_world = Eigen::Matrix3d::Identity();  // columns: local x, y, z (DESIGN.md's axis rule)
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();          // W, D, H along those axes
  double tilt_rad = 0;                                       // local z vs world up
  double volume_m3 = 0;
  double top_height_m = 0;  // highest point; only compared between objects, so any common origin
  // Tilt and angle questions need an up axis a person would agree on (not a
  // sphere's, not a lying object's).
  bool has_up_axis = true;
  // False when only the position and the sorted extents are known: no
  // question that needs the box's orientation (W/D/H, wider, taller, tilts).
  bool axes_known = true;
  std::string confidence = "exact";  // anything else is written into its questions
};

// The objects of a synth scene, from the generator's truth.
std::vector<QaObject> QaObjects(const SynthScene& scene, const std::vector<ObjectTruth>& truth);

// Ground-truth QA pairs of one scene (the paper's IaOR and IaAD templates),
// one JSON object per question as questions.jsonl holds them:
//   {"id": "<scene>/<n>", "frames": [scene], "category": "IaOR" | "IaAD",
//    "kind": "qualitative" | "quantitative", "template": family, "question",
//    "objects": [ids], "answer": {"type": "yes_no", "value": bool}
//                              | {"type": "object", "value": id}
//                              | {"type": "number", "value": x, "unit": "m" | "deg"},
//    "confidence": the lowest of its objects' when not "exact"}
// Relations, all in the world frame of QaObject:
//   left_of   A.center.x < B.center.x           behind  A.center.y > B.center.y (farther away)
//   above     A.center.z > B.center.z           bigger  A.volume > B.volume
//   taller    A.top_height > B.top_height       wider   A.W > B.W
//   distance  |A.center - B.center| (m)         width_of / depth_of / height_of  W / D / H (m)
//   is_tilted tilt > kTiltedDeg                 more_tilted  A.tilt > B.tilt
//   tilt_angle  tilt (deg)                      angle_between  angle between A's and B's local z (deg)
// Angles are asked for (tilt_angle, angle_between) only above
// kTiltedAboveDeg: the ratio bands the answers are scored with are undefined
// at an upright object's 0° (only an exact 0 would meet it), and the
// qualitative is_tilted covers upright objects. Tilt questions skip objects
// without an up axis (a synth scene's spheres and lying objects, whose natural
// up axis is horizontal while their box's most vertical axis is not tilted:
// the question has no single answer). Yes/no answers alternate, so they are
// balanced; phrasings are drawn from `seed`.
std::vector<nlohmann::json> GenerateQuestions(const std::string& scene_name, const std::vector<QaObject>& objects,
                                              uint64_t seed);

}  // namespace spatialpin::synth

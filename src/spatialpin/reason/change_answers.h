#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/reason/scene_compare.h"

namespace spatialpin {

// An answer to a question about what changed between two images (the
// paper's IrSD questions), worked out from the SceneChange alone.
struct ChangeAnswer {
  bool answered = false;      // false: not a change template, needs a VLM
  std::string type;           // "yes_no" | "number" | "object" | "objects" | "count" | "text" | "none"
  std::string text;           // what a person reads: "yes", "12.3 cm", "the red mug", "counter-clockwise"
  std::string evidence;       // the numbers behind it, in cm and degrees
  std::optional<bool> yes;
  std::optional<double> number;  // SI: metres or radians ...
  std::string unit;              // ... "m" | "rad"
  std::optional<int> object_id;  // id in scene A
  std::vector<int> object_ids;   // "objects": ids in scene A
  std::optional<int> count;
};

// The question is read by ParseChangeQuestion (change_question.h): the
// paper's IrSD templates and the families `synth --pairs` asks — whether /
// how far / which way an object moved (in total, vertically, horizontally, or
// along left-right, front-back, up-down), whether / how much / which way it
// rotated about the vertical or about its own W, D or H axis, its inclination
// in either image and how it changed (also as a lean to one side), the
// distance and the angle between two objects in either image and how they
// changed, one object's motion relative to another's, how many / which
// objects moved, rotated or inclined, which moved the most, and the camera's
// move, turn and shot angle. Motion is scene-relative (camera change removed)
// unless the question asks how things appear in the images.
ChangeAnswer AnswerChangeQuestion(const SceneChange& change, const std::string& question);

nlohmann::json ChangeAnswerToJson(const ChangeAnswer& answer);

}  // namespace spatialpin

#pragma once

#include <string>
#include <vector>

#include "spatialpin/reason/scene_compare.h"

namespace spatialpin {

// A question about what changed between two images (the paper's IrSD
// templates), read into what it asks: about whom, which quantity, in which
// image or as a change, and what form of answer. Words are matched whole
// (after lower-casing and dropping punctuation), objects by their names in
// scene A, longest names first.
struct ChangeQuestion {
  enum class Subject { kObject, kPair, kCamera, kScene };
  enum class Quantity {
    kPosition,      // where an object is (or the camera)
    kRotation,      // turn about the vertical, or about one of the object's own axes
    kTilt,          // inclination from the vertical, or lean along a world direction
    kDistance,      // between two objects' centres
    kAngleBetween,  // between two objects' H axes
    kRelativeMotion,  // one object's motion minus another's
    kShotAngle,     // the camera's pitch
  };
  enum class Form {
    kYesNo,
    kNumber,
    kDirection,  // "Along which direction ...", "Which way ..."
    kAxis,       // "Along which axis (W, D, H) ..."
    kDescribe,   // "How does A appear to move ...": direction and distance
    kCount,      // "How many objects ..."
    kList,       // "Which objects ..."
    kMost,       // "Which object moved the most?"
  };
  // The value in one image, or how it changed between them.
  enum class When { kChange, kFirst, kSecond };
  // Which part of a motion: all of it, the vertical or horizontal part, or
  // the signed part along one world axis (x right, y away, z up).
  enum class Component { kTotal, kVertical, kHorizontal, kAlongAxis };

  Subject subject = Subject::kObject;
  Quantity quantity = Quantity::kPosition;
  Form form = Form::kYesNo;
  When when = When::kChange;
  Component component = Component::kTotal;
  int world_axis = -1;  // kAlongAxis (and a tilt's lean): 0 x, 1 y, 2 z
  int sign = 0;         // along world_axis: +1 right / away / up, -1 left / closer / down
  int own_axis = -1;    // kRotation: 0 W, 1 D, 2 H of the object; -1 the vertical
  int sense = 0;        // kRotation seen from above: +1 counter-clockwise, -1 clockwise
  int comparison = 0;   // +1 more / larger / increase, -1 less / smaller / decrease, 0 any change
  bool apparent = false;  // as the images show it, the camera change kept
  std::vector<const ObjectChange*> objects;  // named, in the question's order
  std::string why_not;  // set when the question is none of the templates
};

// Reads `question` against `change`'s objects; why_not is set when it fits no
// template (and then nothing else is meaningful).
ChangeQuestion ParseChangeQuestion(const SceneChange& change, const std::string& question);

}  // namespace spatialpin

#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/reason/answer_parse.h"

namespace spatialpin::vqa {

// The benchmark format: JSONL, one question per line (what `spatialpin synth`
// writes as questions.jsonl):
//   {"id": "scene_0003/7",
//    "frames": ["scene_0003"],            one frame folder (IaOR, IaAD) or two (IrSD),
//                                         relative to the file's folder (or its parent)
//    "category": "IaOR" | "IaAD" | "IrSD",
//    "kind": "qualitative" | "quantitative",
//    "template": "left_of",               the template family
//    "question": "Is the red mug to the left of the box?",
//    "objects": [0, 2],                   ids of the objects it is about (optional)
//    "answer": {"type": "yes_no", "value": true}
//            | {"type": "number", "value": 0.12, "unit": "m"}   any length or angle unit
//            | {"type": "object", "value": 2}
//            | {"type": "objects", "value": [0, 2]}
//            | {"type": "count", "value": 3}
//            | {"type": "direction", "value": "left"}}
struct GroundTruth {
  enum class Type { kYesNo, kNumber, kObject, kObjects, kCount, kDirection };
  Type type = Type::kYesNo;
  bool yes = false;
  double value_si = 0;               // metres or radians
  Dimension dimension = Dimension::kLength;
  std::string unit;                  // as the file gave it
  int object = -1;
  std::vector<int> objects;
  int count = 0;
  std::string direction;
};

struct BenchQuestion {
  std::string id;
  std::vector<std::filesystem::path> frames;  // resolved to existing paths where possible
  std::string category, kind, family, question;
  std::vector<int> objects;
  GroundTruth truth;
  bool Quantitative() const { return kind == "quantitative"; }
};

// Reads a benchmark: a JSONL file, or a folder whose */questions.jsonl are
// read in name order (a `spatialpin synth` dataset). Errors name the file and
// line and the field that is wrong.
std::vector<BenchQuestion> ReadBenchmark(const std::filesystem::path& path);

// The records of any JSONL file (blank lines skipped), e.g. questions.jsonl
// read as raw JSON; throws spatialpin::Error naming "file:line" when a line is
// not JSON.
std::vector<nlohmann::json> ReadJsonLines(const std::filesystem::path& path);

// One line of the format (for importers and tests); frames are written as
// given, relative to the file they go into.
nlohmann::json ToJson(const BenchQuestion& q, const std::vector<std::string>& frames_relative);

}  // namespace spatialpin::vqa

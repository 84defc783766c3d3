#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/reason/answer_parse.h"
#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/eval/vqa/vqa_metrics.h"

namespace spatialpin::vqa {

// A reply scored against the truth, with what was read out of it.
struct ScoredAnswer {
  QuestionScore score;
  std::string parsed;  // the parsed answer as text ("yes", "0.123 m", "object 2"), "" when nothing parsed
};

// Scores a free-form reply deterministically (answer_parse.h). `objects`
// names the scene's objects so replies may refer to them by name; a number
// with no unit is read in `default_length_unit` / degrees.
ScoredAnswer ScoreAnswer(const BenchQuestion& question, const std::string& reply, const std::vector<ObjectName>& objects,
                         const std::string& default_length_unit = "cm");

}  // namespace spatialpin::vqa

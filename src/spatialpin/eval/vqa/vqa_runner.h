#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/eval/vqa/score_answer.h"
#include "spatialpin/eval/vqa/vqa_metrics.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin::vqa {

// Builds the scene of one frame folder (reconstructing it, or reading a
// scene folder). Throws spatialpin::Error when it cannot.
using SceneProvider = std::function<Scene(const std::filesystem::path& frame)>;

// The reply to one question about its scenes (one, or two for IrSD), as text
// the scorer parses. Throws spatialpin::Error when it cannot answer.
using Answerer = std::function<std::string(const BenchQuestion& question, const std::vector<const Scene*>& scenes)>;

// The paper's "direct 3D information" baseline as an Answerer: template
// questions from one scene (reason/geometric_answerer.h), change questions
// (IrSD) from the comparison of two (reason/change_answers.h).
std::string AnswerFromGeometry(const BenchQuestion& question, const std::vector<const Scene*>& scenes);

struct VqaRunOptions {
  int jobs = 1;                          // scenes reconstructed and questions answered in parallel
  std::string default_length_unit = "cm";  // for replies with a bare number
};

struct VqaResult {
  BenchQuestion question;
  std::string reply;
  ScoredAnswer scored;
  double seconds = 0;   // answering time (scene time is in the scene's own entry)
  std::string error;    // why there is no reply (scene or answerer failed); scored as a miss
};

struct VqaSceneEntry {
  std::filesystem::path frame;
  bool ok = false;
  std::string error;
  double seconds = 0;
  int objects = 0;
};

struct VqaRun {
  std::vector<VqaResult> results;        // in benchmark order
  std::vector<VqaSceneEntry> scenes;     // each distinct frame once, in first-use order
  VqaSummary summary;
};

// Builds each distinct frame's scene once, answers every question and scores
// it. A frame that fails loses only its own questions (scored as misses,
// with the reason); an answerer error likewise loses only its question.
VqaRun RunVqa(const std::vector<BenchQuestion>& questions, const SceneProvider& provider, const Answerer& answerer,
              const VqaRunOptions& options);

// OUT/results.jsonl (per question: id, category, kind, template, question,
// frames, reply, parsed, correct | ratio, seconds, error), OUT/scenes.jsonl,
// OUT/summary.json (config + metrics) and OUT/summary.md (the table).
void WriteVqaRun(const VqaRun& run, const std::filesystem::path& out_dir, const std::string& title,
                 const nlohmann::json& config);

}  // namespace spatialpin::vqa

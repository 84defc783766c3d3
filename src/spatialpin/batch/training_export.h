#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace spatialpin::batch {

// One question about one image with its answer, for a training set.
struct QaSample {
  std::string id;               // "<frame>/<n>"
  std::filesystem::path image;  // the frame's rgb.png | rgb.jpg (absolute)
  std::string question, answer;
  std::string context;          // the scene's spatial-context text (batch outputs), "" when none
};

// The QA pairs of a `spatialpin batch` output (each finished frame's
// answers.jsonl: template answers only, not errors or kNotTemplate; the
// image from its result.json frame; context.txt) or of a `spatialpin synth`
// output (index.json's scenes, questions.jsonl with the ground-truth answer
// in words: "Yes." / "No.", "The <name>.", "12.3 cm." / "25°."), in frame
// order. Throws spatialpin::Error naming the folder when it is neither, and
// the file for a bad record.
std::vector<QaSample> CollectQaSamples(const std::filesystem::path& dir);

enum class TrainingFormat { kOpenAi, kLlava };
TrainingFormat ParseTrainingFormat(const std::string& name);  // "openai" | "llava"

struct ExportOptions {
  TrainingFormat format = TrainingFormat::kOpenAi;
  bool data_url = false;               // embed images as base64 data URLs (openai only)
  bool with_context = false;           // put the spatial-context text before the question
  std::filesystem::path image_root;    // image paths relative to this folder; empty: absolute
};

// One training record:
//   openai: {"messages": [{"role": "user", "content": [{"type": "text", "text": Q},
//                          {"type": "image_url", "image_url": {"url": path | data URL}}]},
//                         {"role": "assistant", "content": A}]}
//   llava:  {"id", "image": path, "conversations": [{"from": "human", "value": "<image>\nQ"},
//                                                   {"from": "gpt", "value": A}]}
nlohmann::json SampleToTrainingRecord(const QaSample& sample, const ExportOptions& options);

// Writes every sample of `dir` to `out_file` (atomically): JSON Lines, or one
// JSON array when the file ends in .json (what LLaVA's trainer reads). Image
// paths are relative to `image_root`, by default the output file's folder.
// Returns the number of records; throws spatialpin::Error when there are none.
int WriteTrainingSet(const std::filesystem::path& dir, const std::filesystem::path& out_file, ExportOptions options);

}  // namespace spatialpin::batch

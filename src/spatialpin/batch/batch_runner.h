#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/batch/batch_manifest.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin::batch {

// What happened to one frame; one line of summary.jsonl:
//   {"name", "frame", "status": "ok" | "failed", "reason", "seconds",
//    "objects", "objects_ok", "questions", "answered", "resumed"}
// "resumed": finished by an earlier run and skipped by this one (its
// numbers are that run's).
struct FrameResult {
  std::string name;
  std::string frame;
  bool ok = false;
  std::string reason;  // why it failed
  double seconds = 0;
  int objects = 0, objects_ok = 0;
  int questions = 0, answered = 0;  // answered: a template answer, not an error or kNotTemplate
  bool resumed = false;
};
nlohmann::json FrameResultToJson(const FrameResult& r);
FrameResult FrameResultFromJson(const nlohmann::json& j, const std::string& what);

struct BatchOptions {
  int jobs = 1;  // frames in flight at once
  // Turns each frame into its scene (every scene option, the config file,
  // ablations and the VLM stages), from `jobs` threads at once. Required.
  const ScenePipeline* pipeline = nullptr;
  std::string summary_name = "summary.jsonl";
  // Everything besides the frame and its questions that changes a frame's
  // outputs (the scene flags): a finished frame made with other questions or
  // parameters is redone, never resumed with its old answers.
  nlohmann::json parameters = nlohmann::json::object();
  // Called once per frame as it finishes or is skipped, one call at a time.
  std::function<void(const FrameResult&, int done, int total)> on_frame;
};

struct BatchReport {
  std::vector<FrameResult> frames;  // in the items' order
  int Failed() const;
  int Resumed() const;
};

// Runs every item into `out_dir/<name>/`: the pipeline's files (WriteSceneResult: (scene.json,
// context.txt, axes.png, meshes/, scene.glb, ...), answers.jsonl
// (AnswerToJson per question, or {"question", "error"} when it names an
// object that failed) and result.json (FrameResultToJson). A frame is built
// in `out_dir/.<name>.partial/` and renamed into place when complete, so a
// killed run leaves finished frames whole and unfinished ones invisible; a
// folder holding result.json is skipped as finished. A frame that fails
// (unreadable image, no depth, ...) is recorded with its reason and the
// others go on. Writes `out_dir/<summary_name>` (one FrameResultToJson line
// per item, atomically) at the end. Each frame records its questions and
// options.parameters in inputs.json; a finished frame whose record differs
// (or has none) is rebuilt. `out_dir/.<summary_name>.lock` is held for the
// run: a second run on the same folder and shard is refused. Throws
// spatialpin::Error for jobs < 1, no pipeline, or the lock held.
BatchReport RunBatch(const std::vector<BatchItem>& items, const std::filesystem::path& out_dir,
                     const BatchOptions& options);

// The failed frames as a table for a terminal ("" when none failed).
std::string FailureTable(const BatchReport& report);

}  // namespace spatialpin::batch

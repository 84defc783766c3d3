#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "spatialpin/run/run_progress.h"
#include "spatialpin/reason/reply_parsers.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// The bodies of `spatialpin run`'s stages after the scene. Each writes into
// `out_dir` and returns the names it wrote, relative to `out_dir`.

// context.txt (the spatial-context paragraph) and axes.png (the axes over
// the input image) of the scene folder `scene_dir`: the only place a run
// writes them.
std::vector<std::string> WriteContextStage(const std::filesystem::path& scene_dir,
                                           const std::filesystem::path& out_dir);

// A VLM's answer to one question, with the scene's context already given.
using VlmAsk = std::function<VlmAnswer(const std::string& question)>;

inline constexpr const char* kRunAnswersSchema = "spatialpin-run-answers/1";

// answers.json: {"schema", "answers": [{"question",
//   "geometric": AnswerToJson(...) | {"error": why},
//   "vlm": {"answer", "reasoning"} | {"error": why}   (only with `vlm`)}]}.
// A question that fails (it names a failed object, the VLM refuses) keeps
// its error; the others are still answered.
std::vector<std::string> WriteAnswersStage(const Scene& scene, const std::vector<std::string>& questions,
                                           const VlmAsk& vlm,
                                           const std::filesystem::path& out_dir, RunProgress* progress);

struct PlanStageOptions {
  std::filesystem::path plan_file;  // text as a model writes it, or .json
  int object = -1;                  // the manipulating object (-1: the plan's)
  std::uint64_t seed = 1;
  bool video = true;
  int filmstrip_frames = 6;  // frames/frame_<k>.png: the execution seen from the camera, for the report
};

// plan.json, trajectory.json, animation.glb, video.mp4 (or video_frames/),
// and the filmstrip, for the plan applied to the scene folder.
std::vector<std::string> WritePlanStage(const std::filesystem::path& scene_dir, const PlanStageOptions& options,
                                        const std::filesystem::path& out_dir, RunProgress* progress);

}  // namespace spatialpin

#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spatialpin/pipeline/pipeline_options.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/run/run_input.h"
#include "spatialpin/run/run_progress.h"
#include "spatialpin/run/stage_runner.h"

namespace spatialpin {

// What `spatialpin run` does besides the scene pipeline's own options.
struct RunJobOptions {
  RunInput input;              // an image (with its depth and camera files) or a frame folder
  std::filesystem::path out;   // OUT/<nn>_<stage>/ and OUT/report.html
  std::vector<std::string> questions;  // the answers stage, when any
  std::filesystem::path plan_file;     // the plan stage, when set: text as a model writes it, or .json
  int object = -1;                     // the plan's manipulating object (-1: the plan's own)
  std::uint64_t plan_seed = 1;         // obstacle clusters and RRT*, for the plan and tasks stages
  bool tasks = false;                  // the tasks stage: the pipeline's VLM proposes and plans tasks
  bool video = true;
  std::string from;  // re-run this stage and every later one even when unchanged
  bool force = false;  // write into a non-empty folder that holds no earlier run
};

// Every stage from the input to the report, in OUT/<nn>_<stage>/ with a
// manifest each, skipping stages whose inputs did not change (stage_runner.h):
// input, scene, context, answers, plan, tasks, report. The VLM conversation
// the scene stage saves is resumed by the answers and tasks stages. Checks the
// input, the plan file and the output folder before writing anything; throws
// naming what is wrong.
std::vector<StageOutcome> RunJob(const ScenePipeline& pipeline, const PipelineOptions& pipeline_options,
                                 const RunJobOptions& options, RunProgress* progress);

}  // namespace spatialpin

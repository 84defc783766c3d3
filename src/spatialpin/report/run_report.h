#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace spatialpin {

// A stage folder of a run (OUT/<nn>_<name>/, with its manifest.json).
struct ReportStage {
  std::string name;  // input | scene | context | answers | plan | tasks (others are listed in the timings only)
  std::filesystem::path dir;
};

// The run's HTML report, read from the stage folders under `out` as `spatialpin
// run` lays them out:
//   input    frame/ (rgb, masks/)           scene    scene.json, segmentation/
//   context  context.txt, axes.png          answers  answers.json
//   plan     plan.json, trajectory.json, video.mp4, frames/
//   tasks    tasks.json, tasks/<nn>_<name>/ (trajectory.json, video.mp4, animation.glb)
// It shows the input and its masks, the two-step segmentation, the axes
// image, a top-down map and a side view (inline SVG), the objects table
// (centre, W×D×H in cm, axes, tilt in degrees), the context text, the
// questions with their answers and evidence, the plan with its trajectory
// (filmstrip, video, the path over both maps), the VLM's proposed tasks (each
// one's outcome, and a planned one's path and video), every stage's timing and the
// provenance of each section (stage, backend, parameters, input digests,
// from the manifests). Images are referenced by paths relative to `out`; all
// text is escaped. Throws spatialpin::Error naming a stage file that is
// present but unreadable.
std::string RenderRunReport(const std::filesystem::path& out, const std::vector<ReportStage>& stages);

// Writes RenderRunReport to out/report.html atomically.
void WriteRunReport(const std::filesystem::path& out, const std::vector<ReportStage>& stages);

}  // namespace spatialpin

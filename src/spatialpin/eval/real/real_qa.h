#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spatialpin/synth/questions.h"

namespace spatialpin::real {

// The question templates' view of one imported frame's gt.json
// (real_frame.h), in its gravity-aligned world frame:
//   an object with "axes" gives centre, axes, W×D×H, tilt, volume = W·D·H and
//   top = the highest box corner;
//   an object without them (its "size_m" = sorted extents, e.g. a pose whose
//   orientation is unknown) gives only centre and volume, so it gets no
//   question that needs an orientation (QaObject::axes_known);
//   an object's "confidence" other than "exact" is carried into its questions.
// Objects that share a name are left out, with the reason in `skipped`: a
// question could not say which one it means.
struct FrameQaObjects {
  std::string scene;  // the gt.json's "scene"
  std::vector<synth::QaObject> objects;
  std::vector<std::string> skipped;
};
// Throws spatialpin::Error naming the file and field when the gt.json is not
// an imported frame's or has no gravity (the templates are world-frame).
FrameQaObjects ReadFrameQaObjects(const std::filesystem::path& gt_json);

struct QaBenchmarkSummary {
  int questions = 0;
  std::vector<std::filesystem::path> frames;
  std::vector<std::string> skipped;
};

// Builds a benchmark (bench_question.h) from the ground truth of imported
// frames with the synth generator's templates (synth/questions.h): `src` is
// a frame folder holding gt.json, or a folder of them (read in name order).
// Writes out_dir/bench.jsonl with the frames relative to out_dir; each
// frame's phrasings are drawn from `seed` and its place in that order.
QaBenchmarkSummary WriteQaBenchmark(const std::filesystem::path& src, const std::filesystem::path& out_dir,
                                    uint64_t seed);

}  // namespace spatialpin::real

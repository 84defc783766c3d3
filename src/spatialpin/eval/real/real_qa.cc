#include "spatialpin/eval/real/real_qa.h"

#include <algorithm>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "spatialpin/synth/synth_random.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/geometry/rigid3_json.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::real {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRealGtSchema = "spatialpin-real-gt/1";

synth::QaObject ReadObject(const JsonAt& o, const Rigid3& world_from_camera) {
  synth::QaObject q;
  q.id = o["id"].Int();
  q.name = o["name"].String();
  if (auto c = o.Find("confidence")) q.confidence = c->String();
  q.center_world = world_from_camera * o["center_camera"].Vec3();
  if (auto axes = o.Find("axes")) {
    q.axes_world.col(0) = (*axes)["x"].Vec3();
    q.axes_world.col(1) = (*axes)["y"].Vec3();
    q.axes_world.col(2) = (*axes)["z"].Vec3();
    q.size_m = o["size_world_axes_m"].Vec3();
    q.tilt_rad = o["tilt_from_vertical_deg"].Number() * std::numbers::pi / 180.0;
    q.top_height_m = q.center_world.z() + 0.5 * q.axes_world.row(2).cwiseAbs().dot(q.size_m);
  } else {
    q.size_m = o["size_m"].Vec3();
    q.axes_known = false;
    q.has_up_axis = false;
  }
  q.volume_m3 = q.size_m.prod();
  return q;
}

// The frame folders under `src`, in name order.
std::vector<fs::path> FrameDirs(const fs::path& src) {
  if (fs::is_regular_file(src / "gt.json")) return {src};
  std::vector<fs::path> dirs;
  if (fs::is_directory(src))
    for (const auto& entry : fs::directory_iterator(src))
      if (fs::is_regular_file(entry.path() / "gt.json")) dirs.push_back(entry.path());
  if (dirs.empty())
    throw Error(
        fmt::format("{}: no gt.json here or in its subfolders (give the output of `spatialpin import "
                    "ycbv|sunrgbd`)",
                    src.string()));
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

}  // namespace

FrameQaObjects ReadFrameQaObjects(const fs::path& gt_json) {
  const nlohmann::json doc = ReadJsonFile(gt_json);
  const JsonAt gt(doc, gt_json.string());
  if (const std::string schema = gt["schema"].String(); schema != kRealGtSchema)
    gt["schema"].Fail(fmt::format("is '{}', not {} (an imported real frame's ground truth)", schema, kRealGtSchema));
  const auto world = gt.Find("world_from_camera");
  if (!world)
    gt.Fail(
        "has no 'world_from_camera': the questions are asked in a gravity-aligned frame, and this frame's "
        "gravity is unknown");
  const Rigid3 world_from_camera = RigidFromJson((*world)["matrix"]);
  FrameQaObjects out;
  out.scene = gt["scene"].String();
  std::vector<synth::QaObject> all;
  std::map<std::string, int> named;
  const JsonAt objects = gt["objects"];
  for (size_t k = 0; k < objects.ArraySize(); ++k) {
    all.push_back(ReadObject(objects[k], world_from_camera));
    ++named[all.back().name];
  }
  for (auto& o : all) {
    if (named[o.name] > 1) {
      out.skipped.push_back(fmt::format("{}: object {} left out: {} objects are named '{}'", gt_json.string(), o.id,
                                        named[o.name], o.name));
      continue;
    }
    out.objects.push_back(std::move(o));
  }
  return out;
}

QaBenchmarkSummary WriteQaBenchmark(const fs::path& src, const fs::path& out_dir, uint64_t seed) {
  QaBenchmarkSummary summary;
  std::string lines;
  const std::vector<fs::path> dirs = FrameDirs(src);
  for (size_t k = 0; k < dirs.size(); ++k) {
    FrameQaObjects frame = ReadFrameQaObjects(dirs[k] / "gt.json");
    summary.skipped.insert(summary.skipped.end(), frame.skipped.begin(), frame.skipped.end());
    // The benchmark names frames relative to its own folder (bench_question.h).
    const std::string relative = fs::relative(fs::absolute(dirs[k]), fs::absolute(out_dir)).generic_string();
    for (nlohmann::json& q : synth::GenerateQuestions(frame.scene, frame.objects, synth::MixSeed(seed, k))) {
      q["frames"] = {relative};
      lines += q.dump() + "\n";
      ++summary.questions;
    }
    summary.frames.push_back(dirs[k]);
  }
  fs::create_directories(out_dir);
  WriteFileAtomic(out_dir / "bench.jsonl", lines);
  return summary;
}

}  // namespace spatialpin::real

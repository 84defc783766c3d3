#include "spatialpin/synth/synth_dataset.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <numbers>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "spatialpin/synth/questions.h"
#include "spatialpin/synth/synth_random.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/parallel.h"

namespace spatialpin::synth {
namespace fs = std::filesystem;
namespace {

// Streams of a scene's seed, apart from the layout's attempts.
constexpr uint64_t kNoiseStream = 0x6e6f697365ull;     // "noise"
constexpr uint64_t kQuestionStream = 0x7175657374ull;  // "quest"

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw Error(fmt::format("{}: cannot write", path.string()));
}

}  // namespace

nlohmann::json SynthOptionsJson(const SynthOptions& o) {
  return {{"width", o.width},
          {"height", o.height},
          {"min_objects", o.min_objects},
          {"max_objects", o.max_objects},
          {"depth_noise_rel", o.depth_noise_rel},
          {"depth_scale_error", o.depth_scale_error},
          {"mask_erode_px", o.mask_erode_px},
          {"mask_dilate_px", o.mask_dilate_px}};
}

void PrepareSynthOutput(const fs::path& out_dir, bool force, const std::string& folder_prefix) {
  if (!fs::exists(out_dir)) {
    fs::create_directories(out_dir);
    return;
  }
  if (!fs::is_directory(out_dir)) throw Error(fmt::format("{}: exists and is not a directory", out_dir.string()));
  if (fs::is_empty(out_dir)) return;
  const fs::path index_path = out_dir / "index.json";
  nlohmann::json index;
  if (fs::exists(index_path)) {
    std::ifstream f(index_path);
    index = nlohmann::json::parse(f, nullptr, false);
  }
  if (!index.is_object() || index.value("schema", "") != kIndexSchema)
    throw Error(fmt::format("{}: not empty and not a previous synth output (no {} index.json); refusing to write "
                            "into it",
                            out_dir.string(), kIndexSchema));
  std::set<std::string> ours = {"index.json"};
  for (const auto& s : index.value("scenes", nlohmann::json::array())) ours.insert(s.value("name", ""));
  for (int i = 0; i < index.value("planned_scenes", 0); ++i) ours.insert(fmt::format("{}_{:04d}", folder_prefix, i));
  for (const auto& entry : fs::directory_iterator(out_dir))
    if (!ours.count(entry.path().filename().string()))
      throw Error(fmt::format("{}: holds {}, which synth did not write; refusing to overwrite", out_dir.string(),
                              entry.path().filename().string()));
  if (!force)
    throw Error(fmt::format("{}: holds a previous synth output; pass --force to replace it", out_dir.string()));
  for (const auto& name : ours) fs::remove_all(out_dir / name);
}

nlohmann::json WriteGeneratedFrame(const GeneratedScene& g, const fs::path& dir, const SynthOptions& options,
                                uint64_t seed) {
  const SynthScene& scene = g.scene;
  const DegradedLayers written = Degrade(g.exact, scene, options, MixSeed(seed, scene.index, kNoiseStream));
  Frame frame;
  frame.dir = dir;
  frame.rgb = g.exact.rgb;
  frame.depth_m = written.depth_m;
  frame.camera = scene.camera;
  for (size_t k = 0; k < scene.objects.size(); ++k) {
    const SynthObject& o = scene.objects[k];
    frame.objects.push_back({o.id, o.name, g.truth[k].description, g.truth[k].box});
    frame.masks[o.id] = written.visible[k];
    frame.amodal_masks[o.id] = written.amodal[k];
    frame.mesh_paths[o.id] = dir / "meshes" / fmt::format("obj_{}.ply", o.id);
  }
  fs::create_directories(dir / "meshes");
  for (const auto& o : scene.objects) {
    TriangleMesh mesh = o.primitive.mesh;
    mesh.vertex_colors.assign(mesh.vertices.size(), o.color.rgb);
    WritePly(frame.mesh_paths.at(o.id), mesh);
  }
  WriteFrame(frame, dir, 0.001);
  WriteText(dir / "gt.json", GroundTruthJson(scene, g.truth, options, seed).dump(2) + "\n");
  const auto questions = GenerateQuestions(scene.name, QaObjects(scene, g.truth), MixSeed(seed, scene.index, kQuestionStream));
  std::string lines;
  for (const auto& q : questions) lines += q.dump() + "\n";
  WriteText(dir / "questions.jsonl", lines);
  return {{"name", scene.name},
          {"objects", scene.objects.size()},
          {"shot", ToString(scene.shot)},
          {"questions", questions.size()},
          {"distance_m", scene.distance_m},
          {"fov_v_deg", scene.fov_v_rad * 180.0 / std::numbers::pi}};
}

nlohmann::json WriteSynthDataset(const fs::path& out_dir, int scenes, uint64_t seed, const SynthOptions& options,
                                 bool force, int threads) {
  options.Validate();
  if (scenes < 1 || scenes > 10000) throw Error(fmt::format("synth: --scenes {} must be within 1..10000", scenes));
  PrepareSynthOutput(out_dir, force);
  nlohmann::json index = {{"schema", kIndexSchema},
                          {"seed", seed},
                          {"options", SynthOptionsJson(options)},
                          {"planned_scenes", scenes},
                          {"complete", false},
                          {"scenes", nlohmann::json::array()}};
  // Written first, so that an interrupted run is still recognised as ours.
  WriteText(out_dir / "index.json", index.dump(2) + "\n");
  std::vector<nlohmann::json> entries(scenes);
  ParallelFor(scenes, threads, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const GeneratedScene g = GenerateScene(seed, i, options);
      entries[i] = WriteGeneratedFrame(g, out_dir / g.scene.name, options, seed);
    }
  });
  index["scenes"] = entries;
  index["complete"] = true;
  WriteText(out_dir / "index.json", index.dump(2) + "\n");
  return index;
}

}  // namespace spatialpin::synth

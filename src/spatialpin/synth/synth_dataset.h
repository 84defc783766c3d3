#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/synth/ground_truth.h"
#include "spatialpin/synth/scene_render.h"
#include "spatialpin/synth/synth_scene.h"

namespace spatialpin::synth {

inline constexpr const char* kIndexSchema = "spatialpin-synth-index/1";

// A sampled scene with its exact layers and ground truth.
struct GeneratedScene {
  SynthScene scene;
  SceneRender exact;
  std::vector<ObjectTruth> truth;
};

// Samples and renders scene `index`, re-drawing it (a bounded number of times,
// deterministically) until every object shows enough of itself to be asked about:
// at least kMinVisibleFraction of its silhouette and a few pixels.
inline constexpr double kMinVisibleFraction = 0.15;
GeneratedScene GenerateScene(uint64_t seed, int index, const SynthOptions& options);

// Writes one frame folder: rgb.png, depth.png (mm), camera.json, objects.json,
// masks/ (visible), amodal masks, meshes/obj_<id>.ply (canonical frame),
// gt.json and questions.jsonl. Returns the scene's entry for index.json.
nlohmann::json WriteGeneratedFrame(const GeneratedScene& generated, const std::filesystem::path& dir,
                                const SynthOptions& options, uint64_t seed);

// The options as index.json records them.
nlohmann::json SynthOptionsJson(const SynthOptions& options);

// Makes `out_dir` ready for a synth output: a missing or empty folder, or
// (with `force`) a previous synth output, which it then clears — only
// index.json and the folders that index names (or plans:
// <folder_prefix>_NNNN) are removed. Anything else is refused with a
// spatialpin::Error, so no user file is ever overwritten.
void PrepareSynthOutput(const std::filesystem::path& out_dir, bool force, const std::string& folder_prefix = "scene");

// Writes `scenes` frame folders scene_0000.. and index.json into `out_dir`:
//   {"schema": "spatialpin-synth-index/1", "seed", "options": {...}, "complete": true,
//    "scenes": [{"name", "objects", "shot", "questions", "distance_m", "fov_v_deg"}]}
// `out_dir` must be missing, empty, or a previous synth output (its
// index.json names it so and it holds nothing else); the latter is replaced
// only with `force`. Anything else is refused with a spatialpin::Error, so
// no user file is ever overwritten. `threads` = 0 uses every core; the
// output does not depend on it. Returns the index document.
nlohmann::json WriteSynthDataset(const std::filesystem::path& out_dir, int scenes, uint64_t seed,
                                 const SynthOptions& options, bool force, int threads = 0);

}  // namespace spatialpin::synth

#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/synth/synth_dataset.h"

namespace spatialpin::synth {

inline constexpr const char* kChangesSchema = "spatialpin-synth-changes/1";

// What changed for one object between frames a and b of a pair (ground truth,
// from the generator's own poses). Frames: world A (frame a's world).
struct ObjectMotion {
  int id = 0;
  bool moved = false;             // chosen to change (a static object has all zeros)
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  // OBB centre b (in world A) - centre a
  double yaw_rad = 0;             // YawOf(R_b R_a^T) of the placed primitive, counter-clockwise from above > 0
  bool yaw_observable = false;    // false for shapes whose turn about the vertical does not show (sphere,
                                  // standing or leaning cylinder / cone)
  double yaw_period_rad = 0;      // the object box's symmetry: pi when W and D differ, else pi/2
  double tilt_a_rad = 0, tilt_b_rad = 0;  // ObjectTruth tilts
};

// Two frames of one table: b has some objects moved (always), turned about
// the vertical and tilted, and the camera orbited about the scene centre
// (turned, raised or lowered, nearer or farther) with a changed shot angle.
// Each frame's world is its own camera's gravity-aligned frame, as for a
// single scene; world_a_from_world_b relates them.
struct GeneratedPair {
  std::string name;  // "pair_0007"
  GeneratedScene a, b;
  Rigid3 world_a_from_world_b;
  std::vector<ObjectMotion> motions;  // one per object (same ids in a and b)
};

// Pair `index`: frame a is GenerateScene(seed, index) with at least 3
// objects; the changes are drawn (a bounded number of times, deterministically)
// until every object of b is in view and visible enough. At most
// (objects - 1) / 2 objects change, so the unchanged ones are a majority.
GeneratedPair GeneratePair(uint64_t seed, int index, const SynthOptions& options);

// changes.json:
// {"schema": "spatialpin-synth-changes/1", "pair", "frames": ["<pair>/a", "<pair>/b"],
//  "world_a_from_world_b": 4x4,
//  "camera": {"camera_a_from_camera_b": 4x4, "translation_m": [..] (B's position - A's, world A),
//             "distance_m", "yaw_deg" (counter-clockwise from above > 0), "pitch_a_deg", "pitch_b_deg",
//             "pitch_change_deg", "rotation_deg"},
//  "objects": [{"id", "name", "moved", "translation_m", "distance_m", "yaw_deg", "yaw_observable",
//               "yaw_period_deg", "tilt_a_deg", "tilt_b_deg", "tilt_change_deg"}],
//  "pairs": [{"ids": [i, j], "distance_a_m", "distance_b_m"}]}
nlohmann::json ChangesJson(const GeneratedPair& pair);

// IrSD questions of a pair, in questions.jsonl's schema (questions.h) with
// "category": "IrSD" and "frames": ["<pair>/a", "<pair>/b"]. Families:
// moved, moved_distance, moved_left / moved_right / moved_closer /
// moved_farther, rotated, rotation_angle, rotated_clockwise /
// rotated_counter_clockwise, more_tilted, tilt_change, distance_increased /
// distance_decreased, moved_most, camera_moved, camera_distance, camera_yaw,
// camera_shot_angle. Yes/no questions are asked only with a clear margin.
std::vector<nlohmann::json> GeneratePairQuestions(const GeneratedPair& pair, uint64_t seed);

// Writes pairs pair_0000.. into `out_dir`, each with a/ and b/ (scene folders
// as WriteGeneratedFrame writes them, names "<pair>/a" and "<pair>/b"),
// changes.json and questions.jsonl (the IrSD questions), and index.json
// (schema spatialpin-synth-index/1 with "kind": "pairs"). Output folder rules,
// threads and determinism as WriteSynthDataset.
nlohmann::json WriteSynthPairs(const std::filesystem::path& out_dir, int pairs, uint64_t seed,
                               const SynthOptions& options, bool force, int threads = 0);

}  // namespace spatialpin::synth

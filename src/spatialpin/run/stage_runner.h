#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spatialpin/run/run_progress.h"

namespace spatialpin {

inline constexpr const char* kStageManifestSchema = "spatialpin-run-stage/1";

// What a stage sees while it runs.
struct StageContext {
  std::filesystem::path dir;  // OUT/<nn>_<stage>/, empty when it starts
  RunProgress* progress = nullptr;
};

// One stage of `spatialpin run`. Its outputs go into OUT/<nn>_<name>/, where
// nn is `number` (fixed per stage, so folder names do not shift when an
// optional stage is left out). A stage is skipped when its manifest holds the
// same input digests, parameters and backend, and every output it listed
// still exists.
struct StageDef {
  int number = 0;
  std::string name;
  std::vector<std::filesystem::path> inputs;  // files or folders, hashed when the stage is reached
  nlohmann::json parameters = nlohmann::json::object();  // everything else that changes the outputs
  std::string backend;                        // who computes it, for the provenance
  // Writes the outputs into ctx.dir; returns their paths relative to it
  // ("../x" for a file beside the stage folders). The manifest lists them
  // relative to the run folder, and a later skip checks they exist.
  std::function<std::vector<std::string>(const StageContext&)> run;
};

struct StageOutcome {
  std::string name;
  std::filesystem::path dir;
  bool skipped = false;
  double elapsed_s = 0;   // this invocation (0 when skipped)
  nlohmann::json manifest;
};

struct RunOptions {
  std::string from;  // "" or a stage name: that stage and every later one run even when unchanged
  RunProgress* progress = nullptr;
};

// OUT/<nn>_<name>.
std::filesystem::path StageDir(const std::filesystem::path& out, int number, const std::string& name);

// SHA-256 of a file's bytes; of a folder, of its files' relative paths and
// digests in sorted order (so a renamed or added mask changes it). Throws
// spatialpin::Error naming a missing path.
std::string DigestPath(const std::filesystem::path& path);

// Runs `stages` in order. A stage that runs starts from an empty folder (so
// nothing stale survives) and has its manifest written only after it
// succeeded: a failed or killed stage runs again next time. Throws the
// stage's spatialpin::Error prefixed with "stage <name>: ", or an Error for a
// `from` that names no stage.
std::vector<StageOutcome> RunStages(const std::filesystem::path& out, const std::vector<StageDef>& stages,
                                    const RunOptions& options);

// Every file under `dir` (recursively), relative to it, sorted; for a stage
// that lists whatever its writer produced.
std::vector<std::string> FilesUnder(const std::filesystem::path& dir);

// The manifest of a stage folder; nullopt when absent or unreadable.
std::optional<nlohmann::json> ReadStageManifest(const std::filesystem::path& stage_dir);

}  // namespace spatialpin

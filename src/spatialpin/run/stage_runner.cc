#include "spatialpin/run/stage_runner.h"

#include <algorithm>
#include <chrono>
#include <ctime>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/sha256.h"

namespace spatialpin {
namespace fs = std::filesystem;
namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The manifest's key for an input: relative to the run folder when inside
// it, so a moved run folder still matches; else the path as given.
std::string InputKey(const fs::path& out, const fs::path& input) {
  const fs::path rel = input.lexically_proximate(out);
  return rel.empty() || *rel.begin() == ".." ? input.string() : rel.generic_string();
}

// Why the stage cannot be skipped, or "" when it can.
std::string WhyRun(const fs::path& out, const std::optional<nlohmann::json>& old, const nlohmann::json& inputs,
                   const StageDef& stage) {
  if (!old) return "no manifest";
  if (old->value("schema", "") != kStageManifestSchema) return "manifest of another version";
  if (old->value("inputs", nlohmann::json()) != inputs) return "inputs changed";
  if (old->value("parameters", nlohmann::json()) != stage.parameters) return "parameters changed";
  if (old->value("backend", "") != stage.backend) return "backend changed";
  for (const auto& o : old->value("outputs", nlohmann::json::array()))
    if (!o.is_string() || !fs::exists(out / o.get<std::string>())) return "an output is missing";
  return "";
}

// Written into a stage folder before the stage runs: the folder is ours even
// when the stage was killed before its manifest.
constexpr const char* kStageMarker = ".spatialpin-stage";

// Empties a stage folder for a re-run, removing only what is provably ours
// (never a user's file that happens to sit in OUT/01_scene/): the outputs its
// manifest lists, or everything when only our marker is there (a stage that
// failed or was killed). Anything else left refuses the run.
void ClearStageDir(const fs::path& dir, const fs::path& out, const std::optional<nlohmann::json>& old) {
  if (!fs::exists(dir)) return;
  if (!fs::is_directory(dir)) throw Error(fmt::format("{}: exists and is not a folder", dir.string()));
  if (!old && fs::exists(dir / kStageMarker)) {
    fs::remove_all(dir);
    return;
  }
  if (old)
    for (const auto& o : old->value("outputs", nlohmann::json::array())) {
      if (!o.is_string()) continue;
      const fs::path file = (out / o.get<std::string>()).lexically_normal();
      const fs::path rel = file.lexically_relative(dir.lexically_normal());
      if (rel.empty() || *rel.begin() == ".." || fs::is_directory(fs::symlink_status(file))) continue;  // not in this stage
      fs::remove(file);
    }
  fs::remove(dir / "manifest.json");
  fs::remove(dir / kStageMarker);
  std::vector<fs::path> folders;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_directory() && !e.is_symlink()) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) { return a.native().size() > b.native().size(); });
  for (const fs::path& f : folders)
    if (fs::is_empty(f)) fs::remove(f);
  if (fs::is_empty(dir)) return;
  const fs::path left = fs::recursive_directory_iterator(dir)->path();
  throw Error(fmt::format("{}: no manifest of an earlier run lists it, so it is not ours to remove; move it away or "
                          "choose another -o",
                          left.string()));
}

}  // namespace

fs::path StageDir(const fs::path& out, int number, const std::string& name) {
  return out / fmt::format("{:02d}_{}", number, name);
}

std::string DigestPath(const fs::path& path) {
  if (fs::is_regular_file(path)) return Sha256Hex(ReadFileBytes(path));
  if (!fs::is_directory(path)) throw Error(fmt::format("{}: no such file or folder", path.string()));
  std::vector<std::string> lines;
  for (const auto& e : fs::recursive_directory_iterator(path))
    if (e.is_regular_file())
      lines.push_back(e.path().lexically_relative(path).generic_string() + '\0' + Sha256Hex(ReadFileBytes(e.path())));
  std::sort(lines.begin(), lines.end());
  std::string all;
  for (const std::string& l : lines) all += l + '\n';
  return Sha256Hex(all);
}

std::vector<std::string> FilesUnder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path().lexically_relative(dir).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

std::optional<nlohmann::json> ReadStageManifest(const fs::path& stage_dir) {
  if (!fs::exists(stage_dir / "manifest.json")) return std::nullopt;
  try {
    return ReadJsonFile(stage_dir / "manifest.json");
  } catch (const Error&) {
    return std::nullopt;
  }
}

std::vector<StageOutcome> RunStages(const fs::path& out, const std::vector<StageDef>& stages,
                                    const RunOptions& options) {
  size_t first_forced = stages.size();
  if (!options.from.empty()) {
    const auto it = std::find_if(stages.begin(), stages.end(), [&](const StageDef& s) { return s.name == options.from; });
    if (it == stages.end()) {
      std::string names;
      for (const StageDef& s : stages) names += (names.empty() ? "" : ", ") + s.name;
      throw Error(fmt::format("--from {}: no such stage in this run (stages: {})", options.from, names));
    }
    first_forced = static_cast<size_t>(it - stages.begin());
  }
  std::vector<StageOutcome> outcomes;
  const int count = static_cast<int>(stages.size());
  for (size_t i = 0; i < stages.size(); ++i) {
    const StageDef& stage = stages[i];
    const fs::path dir = StageDir(out, stage.number, stage.name);
    nlohmann::json inputs = nlohmann::json::object();
    for (const fs::path& in : stage.inputs) {
      try {
        inputs[InputKey(out, in)] = DigestPath(in);
      } catch (const Error& e) {
        throw Error(fmt::format("stage {}: input {}", stage.name, e.what()));
      }
    }
    const auto old = ReadStageManifest(dir);
    const std::string why = i >= first_forced ? "--from " + options.from : WhyRun(out, old, inputs, stage);
    StageOutcome outcome{stage.name, dir, false, 0, {}};
    if (why.empty()) {
      if (options.progress) options.progress->StageSkipped(int(i) + 1, count, stage.name, "unchanged");
      outcome.skipped = true;
      outcome.manifest = *old;
      outcomes.push_back(std::move(outcome));
      continue;
    }
    std::optional<double> estimate;
    if (old && old->contains("elapsed_s") && (*old)["elapsed_s"].is_number()) estimate = (*old)["elapsed_s"].get<double>();
    if (options.progress) options.progress->StageStarted(int(i) + 1, count, stage.name, estimate);
    ClearStageDir(dir, out, old);
    fs::create_directories(dir);
    WriteFileAtomic(dir / kStageMarker, "");
    const std::string started = UtcNow();
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::json produced = nlohmann::json::array();
    try {
      for (const std::string& o : stage.run(StageContext{dir, options.progress}))
        if (o != kStageMarker) produced.push_back((dir.filename() / o).lexically_normal().generic_string());
      // Every file the stage left in its folder is listed too, so that a re-run may remove it (and only it).
      for (const std::string& o : FilesUnder(dir)) {
        const std::string rel = (dir.filename() / o).generic_string();
        if (o != kStageMarker && std::find(produced.begin(), produced.end(), rel) == produced.end()) produced.push_back(rel);
      }
    } catch (const Error& e) {
      if (options.progress) options.progress->StageFinished("failed");
      throw Error(fmt::format("stage {}: {}", stage.name, e.what()));
    }
    outcome.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (options.progress) options.progress->StageFinished("done");
    outcome.manifest = {{"schema", kStageManifestSchema},
                        {"stage", stage.name},
                        {"number", stage.number},
                        {"inputs", inputs},
                        {"parameters", stage.parameters},
                        {"backend", stage.backend},
                        {"started_utc", started},
                        {"elapsed_s", outcome.elapsed_s},
                        {"why_run", why},
                        {"outputs", produced}};
    WriteJsonFileAtomic(dir / "manifest.json", outcome.manifest);
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

}  // namespace spatialpin

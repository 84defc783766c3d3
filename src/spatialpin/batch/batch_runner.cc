#include "spatialpin/batch/batch_runner.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/reason/vlm_pipeline.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/file_lock.h"

namespace spatialpin::batch {
namespace {

namespace fs = std::filesystem;

constexpr const char* kResultFile = "result.json";
constexpr const char* kInputsFile = "inputs.json";

nlohmann::json FrameInputs(const BatchItem& item, const BatchOptions& options) {
  return {{"questions", item.questions}, {"parameters", options.parameters}};
}

// Whether the finished frame in `done` was made from these questions and parameters.
bool SameInputs(const fs::path& done, const nlohmann::json& inputs) {
  try {
    return fs::exists(done / kInputsFile) && ReadJsonFile(done / kInputsFile) == inputs;
  } catch (const Error&) {
    return false;
  }
}

// Reconstructs, answers and writes one frame into `dir` (a fresh folder).
void BuildFrame(const BatchItem& item, const fs::path& dir, const BatchOptions& options, FrameResult& r) {
  fs::create_directories(dir);
  SceneResult result = options.pipeline->Reconstruct(item.frame);
  WriteSceneResult(result, dir);
  const Scene& scene = result.scene;
  r.objects = static_cast<int>(scene.objects.size());
  for (const SceneObject& o : scene.objects) r.objects_ok += o.ok;

  std::string answers;
  for (const std::string& q : item.questions) {
    nlohmann::json record;
    try {
      const Answer answer = AnswerGeometric(scene, q);
      record = AnswerToJson(q, answer);
      r.answered += answer.type != Answer::Type::kNotTemplate;
    } catch (const Error& e) {
      record = {{"question", q}, {"error", e.what()}};
    }
    // With --vlm the frame's conversation answers too, through the pipeline's rate limiter.
    if (result.conversation) {
      try {
        const VlmAnswer a = result.conversation->Ask(q);
        record["vlm"] = {{"answer", a.answer}, {"reasoning", a.reasoning}};
      } catch (const Error& e) {
        record["vlm"] = {{"error", e.what()}};
      }
    }
    // Bad UTF-8 in a message is replaced: the frame's finished reconstruction must not be thrown away for it.
    answers += record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  }
  r.questions = static_cast<int>(item.questions.size());
  WriteFileAtomic(dir / "answers.jsonl", answers);
}

FrameResult ProcessFrame(const BatchItem& item, const fs::path& out_dir, const BatchOptions& options) {
  const fs::path done = out_dir / item.name;
  FrameResult r;
  r.name = item.name;
  r.frame = item.frame.string();
  const nlohmann::json inputs = FrameInputs(item, options);
  // Made with other questions or flags: redone (the folder is ours, result.json says so).
  if (fs::exists(done / kResultFile) && !SameInputs(done, inputs)) fs::remove_all(done);
  if (fs::exists(done / kResultFile)) {
    try {
      r = FrameResultFromJson(ReadJsonFile(done / kResultFile), (done / kResultFile).string());
      r.resumed = true;
    } catch (const Error& e) {
      r.reason = e.what();
    }
    return r;
  }
  if (fs::exists(done)) {
    r.reason = fmt::format("{}: exists but holds no {} (not a finished batch frame); remove it to redo the frame",
                           done.string(), kResultFile);
    return r;
  }
  const fs::path partial = out_dir / ("." + item.name + ".partial");
  const auto start = std::chrono::steady_clock::now();
  try {
    fs::remove_all(partial);  // left by a killed run
    BuildFrame(item, partial, options, r);
    r.ok = true;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteJsonFileAtomic(partial / kInputsFile, inputs);
    WriteJsonFileAtomic(partial / kResultFile, FrameResultToJson(r));
    fs::rename(partial, done);
  } catch (const std::exception& e) {  // spatialpin::Error, and OpenCV's or the filesystem's on a corrupt input
    r = FrameResult{};
    r.name = item.name;
    r.frame = item.frame.string();
    r.reason = e.what();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::error_code ignored;
    fs::remove_all(partial, ignored);
  }
  return r;
}

}  // namespace

nlohmann::json FrameResultToJson(const FrameResult& r) {
  return {
      {"name", r.name},         {"frame", r.frame},     {"status", r.ok ? "ok" : "failed"}, {"reason", r.reason},
      {"seconds", r.seconds},   {"objects", r.objects}, {"objects_ok", r.objects_ok},       {"questions", r.questions},
      {"answered", r.answered}, {"resumed", r.resumed}};
}

FrameResult FrameResultFromJson(const nlohmann::json& j, const std::string& what) {
  const JsonAt at(j, what);
  FrameResult r;
  r.name = at["name"].String();
  r.frame = at["frame"].String();
  const std::string status = at["status"].String();
  if (status != "ok" && status != "failed") at["status"].Fail("must be \"ok\" or \"failed\"");
  r.ok = status == "ok";
  r.reason = at["reason"].String();
  r.seconds = at["seconds"].Number();
  r.objects = at["objects"].Int();
  r.objects_ok = at["objects_ok"].Int();
  r.questions = at["questions"].Int();
  r.answered = at["answered"].Int();
  r.resumed = at["resumed"].Bool();
  return r;
}

int BatchReport::Failed() const {
  int n = 0;
  for (const FrameResult& f : frames) n += !f.ok;
  return n;
}

int BatchReport::Resumed() const {
  int n = 0;
  for (const FrameResult& f : frames) n += f.resumed;
  return n;
}

BatchReport RunBatch(const std::vector<BatchItem>& items, const fs::path& out_dir, const BatchOptions& options) {
  if (options.jobs < 1) throw Error(fmt::format("--jobs {}: must be at least 1", options.jobs));
  if (!options.pipeline) throw Error("batch: no scene pipeline given");
  fs::create_directories(out_dir);
  const FileLock lock(out_dir / ("." + options.summary_name + ".lock"), "spatialpin batch writing " + options.summary_name);
  BatchReport report;
  report.frames.resize(items.size());
  std::atomic<size_t> next{0};
  std::mutex progress;
  int done = 0;
  const auto worker = [&] {
    for (size_t i; (i = next++) < items.size();) {
      report.frames[i] = ProcessFrame(items[i], out_dir, options);
      std::lock_guard<std::mutex> lock(progress);
      ++done;
      if (options.on_frame) options.on_frame(report.frames[i], done, static_cast<int>(items.size()));
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(options.jobs, static_cast<int>(items.size()));
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();

  std::string summary;
  for (const FrameResult& f : report.frames) summary += FrameResultToJson(f).dump() + "\n";
  WriteFileAtomic(out_dir / options.summary_name, summary);
  return report;
}

std::string FailureTable(const BatchReport& report) {
  size_t width = 5;
  for (const FrameResult& f : report.frames)
    if (!f.ok) width = std::max(width, f.name.size());
  std::string table;
  for (const FrameResult& f : report.frames)
    if (!f.ok) table += fmt::format("  {:<{}}  {}\n", f.name, width, f.reason);
  if (table.empty()) return "";
  return fmt::format("failed frames ({} of {}):\n  {:<{}}  reason\n", report.Failed(), report.frames.size(), "frame",
                     width) +
         table;
}

}  // namespace spatialpin::batch

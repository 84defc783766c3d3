#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace spatialpin {

// Progress of `spatialpin run`: the stage, what it is working on (an object,
// a question), the elapsed time and an estimate (the stage's previous
// duration). On a terminal one live line is redrawn in place; in a log, plain
// lines: one when a stage starts, one per detail, one when it ends.
class RunProgress {
 public:
  RunProgress(std::FILE* stream, bool live);
  ~RunProgress();
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;

  // True when `stream` is a terminal (isatty).
  static bool IsTerminal(std::FILE* stream);

  void StageStarted(int index, int count, const std::string& stage, std::optional<double> estimate_s);
  void Detail(const std::string& what);
  void StageFinished(const std::string& outcome);  // "done", "failed"; the elapsed time is added
  void StageSkipped(int index, int count, const std::string& stage, const std::string& why);

 private:
  std::string Line() const;  // under mutex_
  void Draw();               // under mutex_
  void Tick();

  std::FILE* stream_;
  bool live_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, active_ = false;
  std::string prefix_, detail_;
  std::optional<double> estimate_s_;
  std::chrono::steady_clock::time_point started_;
  std::thread ticker_;
};

}  // namespace spatialpin

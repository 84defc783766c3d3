#include "spatialpin/run/run_progress.h"

#include <unistd.h>

#include <fmt/format.h>

namespace spatialpin {
namespace {

std::string Seconds(double s) { return s < 10 ? fmt::format("{:.1f} s", s) : fmt::format("{:.0f} s", s); }

}  // namespace

RunProgress::RunProgress(std::FILE* stream, bool live) : stream_(stream), live_(live) {
  if (live_) ticker_ = std::thread([this] { Tick(); });
}

RunProgress::~RunProgress() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

bool RunProgress::IsTerminal(std::FILE* stream) { return ::isatty(::fileno(stream)) == 1; }

std::string RunProgress::Line() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  std::string line = prefix_;
  if (!detail_.empty()) line += ": " + detail_;
  line += fmt::format(" · {}", Seconds(elapsed));
  if (estimate_s_) line += fmt::format(" (last run {})", Seconds(*estimate_s_));
  return line;
}

void RunProgress::Draw() {
  std::fprintf(stream_, "\r\033[K%s", Line().c_str());
  std::fflush(stream_);
}

void RunProgress::Tick() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(250));
    if (active_ && !stop_) Draw();
  }
}

void RunProgress::StageStarted(int index, int count, const std::string& stage, std::optional<double> estimate_s) {
  std::lock_guard lock(mutex_);
  prefix_ = fmt::format("[{}/{}] {}", index, count, stage);
  detail_.clear();
  estimate_s_ = estimate_s;
  started_ = std::chrono::steady_clock::now();
  active_ = true;
  if (live_) {
    Draw();
  } else {
    std::fprintf(stream_, "%s: started%s\n", prefix_.c_str(),
                 estimate_s ? fmt::format(" (last run took {})", Seconds(*estimate_s)).c_str() : "");
    std::fflush(stream_);
  }
}

void RunProgress::Detail(const std::string& what) {
  std::lock_guard lock(mutex_);
  detail_ = what;
  if (live_) {
    Draw();
  } else {
    std::fprintf(stream_, "%s: %s\n", prefix_.c_str(), what.c_str());
    std::fflush(stream_);
  }
}

void RunProgress::StageFinished(const std::string& outcome) {
  std::lock_guard lock(mutex_);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  std::fprintf(stream_, "%s%s: %s in %s\n", live_ ? "\r\033[K" : "", prefix_.c_str(), outcome.c_str(),
               Seconds(elapsed).c_str());
  std::fflush(stream_);
  active_ = false;
}

void RunProgress::StageSkipped(int index, int count, const std::string& stage, const std::string& why) {
  std::lock_guard lock(mutex_);
  std::fprintf(stream_, "%s[%d/%d] %s: skipped (%s)\n", live_ ? "\r\033[K" : "", index, count, stage.c_str(),
               why.c_str());
  std::fflush(stream_);
}

}  // namespace spatialpin

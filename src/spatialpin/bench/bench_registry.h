#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace spatialpin::bench {

// The timed part of a stage; it runs on the calling thread.
using BenchBody = std::function<void()>;
// Builds a stage's fixed inputs once (untimed) and returns the body to time.
using BenchSetup = std::function<BenchBody()>;

struct BenchStage {
  std::string name;         // "<domain>.<what>", e.g. render.mask_642_views_128px
  std::string description;  // what one repetition does
  BenchSetup setup;
};

// The stages `spatialpin bench` can run, in registration order. Each domain
// adds its stages with one Register<Domain>BenchStages(registry) call from
// the bench command.
class BenchRegistry {
 public:
  // Throws spatialpin::Error for an empty or already registered name, or no setup.
  void Register(std::string name, std::string description, BenchSetup setup);
  const std::vector<BenchStage>& stages() const { return stages_; }
  // Throws spatialpin::Error listing the known stages when `name` is not one.
  const BenchStage& Find(const std::string& name) const;

 private:
  std::vector<BenchStage> stages_;
};

// Wall-time statistics of one stage, in milliseconds.
struct BenchTiming {
  std::string name;
  std::string description;
  int repetitions = 0;
  double median_ms = 0, min_ms = 0, p90_ms = 0;
};

// Median (mean of the middle two for an even count), minimum and 90th
// percentile (nearest rank) of per-repetition times. Throws spatialpin::Error
// when there are none.
BenchTiming Summarize(const std::string& name, const std::string& description, std::vector<double> times_ms);

// Runs the stage's setup, one untimed warm-up of the body, then `repetitions`
// timed calls measured with std::chrono::steady_clock. Throws
// spatialpin::Error for repetitions < 1; errors of the stage propagate.
BenchTiming RunBenchStage(const BenchStage& stage, int repetitions);

// A fixed-width table: stage, median, min, p90, repetitions, description.
std::string FormatBenchTable(const std::vector<BenchTiming>& timings);
// {"unit": "ms", "stages": [{"name", "description", "repetitions", "median_ms", "min_ms", "p90_ms"}]}
nlohmann::json BenchJson(const std::vector<BenchTiming>& timings);

}  // namespace spatialpin::bench

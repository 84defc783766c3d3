#include "spatialpin/bench/bench_registry.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "spatialpin/util/error.h"

namespace spatialpin::bench {

void BenchRegistry::Register(std::string name, std::string description, BenchSetup setup) {
  if (name.empty()) throw Error("bench: a stage needs a name");
  if (!setup) throw Error(fmt::format("bench: stage '{}' has no setup function", name));
  for (const auto& s : stages_)
    if (s.name == name) throw Error(fmt::format("bench: stage '{}' is registered twice", name));
  stages_.push_back({std::move(name), std::move(description), std::move(setup)});
}

const BenchStage& BenchRegistry::Find(const std::string& name) const {
  for (const auto& s : stages_)
    if (s.name == name) return s;
  std::vector<std::string> known;
  for (const auto& s : stages_) known.push_back(s.name);
  throw Error(fmt::format("bench: unknown stage '{}'; known stages: {}", name,
                          known.empty() ? std::string("(none)") : fmt::format("{}", fmt::join(known, ", "))));
}

BenchTiming Summarize(const std::string& name, const std::string& description, std::vector<double> times_ms) {
  if (times_ms.empty()) throw Error(fmt::format("bench: stage '{}' has no timed repetitions", name));
  std::sort(times_ms.begin(), times_ms.end());
  const size_t n = times_ms.size();
  BenchTiming t;
  t.name = name;
  t.description = description;
  t.repetitions = static_cast<int>(n);
  t.min_ms = times_ms.front();
  t.median_ms = n % 2 == 1 ? times_ms[n / 2] : 0.5 * (times_ms[n / 2 - 1] + times_ms[n / 2]);
  const size_t rank = static_cast<size_t>(std::ceil(0.9 * static_cast<double>(n)));
  t.p90_ms = times_ms[std::max<size_t>(rank, 1) - 1];
  return t;
}

BenchTiming RunBenchStage(const BenchStage& stage, int repetitions) {
  if (repetitions < 1)
    throw Error(fmt::format("bench: repetitions must be at least 1 (got {}) for stage '{}'", repetitions, stage.name));
  const BenchBody body = stage.setup();
  if (!body) throw Error(fmt::format("bench: stage '{}' setup returned no body", stage.name));
  body();  // warm-up: caches, lazily grown scratch buffers
  std::vector<double> times_ms;
  times_ms.reserve(repetitions);
  for (int i = 0; i < repetitions; ++i) {
    const auto start = std::chrono::steady_clock::now();
    body();
    const auto stop = std::chrono::steady_clock::now();
    times_ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
  }
  return Summarize(stage.name, stage.description, std::move(times_ms));
}

std::string FormatBenchTable(const std::vector<BenchTiming>& timings) {
  size_t width = 5;  // "stage"
  for (const auto& t : timings) width = std::max(width, t.name.size());
  std::string out = fmt::format("{:<{}}  {:>10}  {:>10}  {:>10}  {:>5}  {}\n", "stage", width, "median ms", "min ms",
                                "p90 ms", "reps", "description");
  for (const auto& t : timings)
    out += fmt::format("{:<{}}  {:>10.3f}  {:>10.3f}  {:>10.3f}  {:>5}  {}\n", t.name, width, t.median_ms, t.min_ms,
                       t.p90_ms, t.repetitions, t.description);
  return out;
}

nlohmann::json BenchJson(const std::vector<BenchTiming>& timings) {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& t : timings)
    stages.push_back({{"name", t.name},
                      {"description", t.description},
                      {"repetitions", t.repetitions},
                      {"median_ms", t.median_ms},
                      {"min_ms", t.min_ms},
                      {"p90_ms", t.p90_ms}});
  return {{"unit", "ms"}, {"stages", stages}};
}

}  // namespace spatialpin::bench

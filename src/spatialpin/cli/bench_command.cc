// `spatialpin bench`: times the registered stages with fixed inputs.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "spatialpin/cli/commands.h"
#include "spatialpin/bench/bench_registry.h"
#include "spatialpin/bench/stages.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {
namespace {

struct BenchOptions {
  bool json = false;
  std::vector<std::string> stages;
  int repeat = 10;
};

bench::BenchRegistry AllStages() {
  bench::BenchRegistry registry;
  bench::RegisterRenderBenchStages(registry);
  bench::RegisterGeometryBenchStages(registry);
  bench::RegisterSceneBenchStages(registry);
  bench::RegisterSynthBenchStages(registry);
  bench::RegisterPlanBenchStages(registry);
  bench::RegisterModelBenchStages(registry);
  return registry;
}

void RunBench(const BenchOptions& options) {
  if (options.repeat < 1) throw Error(fmt::format("bench: --repeat must be at least 1, got {}", options.repeat));
  const bench::BenchRegistry registry = AllStages();
  std::vector<const bench::BenchStage*> selected;
  for (const auto& name : options.stages) selected.push_back(&registry.Find(name));
  if (options.stages.empty())
    for (const auto& stage : registry.stages()) selected.push_back(&stage);

  std::vector<bench::BenchTiming> timings;
  for (const bench::BenchStage* stage : selected) {
    if (!options.json) std::fprintf(stderr, "bench: running %s\n", stage->name.c_str());
    timings.push_back(bench::RunBenchStage(*stage, options.repeat));
  }
  const std::string out = options.json ? bench::BenchJson(timings).dump(2) + "\n" : bench::FormatBenchTable(timings);
  std::fputs(out.c_str(), stdout);
}

}  // namespace

void RegisterBenchCommand(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the core stages on fixed inputs (one core) and print per-stage median, min and p90 wall times");
  cmd->add_flag("--json", options->json, "Print JSON instead of a table");
  cmd->add_option("--stage", options->stages, "Run only these stages (repeatable); default: all. The models.* stages exist when "
                  "$SPATIALPIN_BENCH_MODELS names a folder written by scripts/make_torch_models.py --full")
      ->type_name("NAME");
  cmd->add_option("--repeat", options->repeat, "Timed repetitions per stage, after one warm-up run")
      ->capture_default_str();
  cmd->callback([options] { RunBench(*options); });
}

}  // namespace spatialpin::cli

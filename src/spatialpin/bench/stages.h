#pragma once

#include "spatialpin/bench/bench_registry.h"

namespace spatialpin::bench {

// Stage sets by domain, each with fixed (seeded) inputs; the bench command
// registers them all.
void RegisterRenderBenchStages(BenchRegistry& registry);    // render.*
void RegisterGeometryBenchStages(BenchRegistry& registry);  // geometry.*
void RegisterSceneBenchStages(BenchRegistry& registry);     // scene.*
void RegisterSynthBenchStages(BenchRegistry& registry);     // synth.*
void RegisterPlanBenchStages(BenchRegistry& registry);      // plan.*
// models.*: full-size model shapes from $SPATIALPIN_BENCH_MODELS (written by
// scripts/make_torch_models.py --full DIR); none when it is unset.
void RegisterModelBenchStages(BenchRegistry& registry);

}  // namespace spatialpin::bench

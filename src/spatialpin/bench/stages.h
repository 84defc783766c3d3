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

}  // namespace spatialpin::bench

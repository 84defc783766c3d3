#include "spatialpin/bench/bench_registry.h"

#include <string>

#include <gtest/gtest.h>

#include "spatialpin/bench/stages.h"
#include "spatialpin/util/error.h"

namespace spatialpin::bench {
namespace {

TEST(BenchRegistry, FindsStagesAndNamesTheKnownOnesOnAMiss) {
  BenchRegistry registry;
  registry.Register("a.first", "one", [] { return [] {}; });
  registry.Register("b.second", "two", [] { return [] {}; });
  ASSERT_EQ(registry.stages().size(), 2u);
  EXPECT_EQ(registry.stages()[0].name, "a.first");
  EXPECT_EQ(registry.Find("b.second").description, "two");
  try {
    registry.Find("c.third");
    FAIL() << "no error for an unknown stage";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("c.third"), std::string::npos) << message;
    EXPECT_NE(message.find("a.first, b.second"), std::string::npos) << message;
  }
}

TEST(BenchRegistry, RejectsDuplicateAndUnnamedStages) {
  BenchRegistry registry;
  registry.Register("x", "", [] { return [] {}; });
  EXPECT_THROW(registry.Register("x", "again", [] { return [] {}; }), Error);
  EXPECT_THROW(registry.Register("", "no name", [] { return [] {}; }), Error);
  EXPECT_THROW(registry.Register("y", "no setup", BenchSetup()), Error);
}

TEST(BenchRegistry, SummarizesMedianMinAndNearestRankP90) {
  const BenchTiming odd = Summarize("s", "d", {5, 1, 4, 2, 3});
  EXPECT_EQ(odd.repetitions, 5);
  EXPECT_DOUBLE_EQ(odd.median_ms, 3);
  EXPECT_DOUBLE_EQ(odd.min_ms, 1);
  EXPECT_DOUBLE_EQ(odd.p90_ms, 5);  // rank ceil(4.5) = 5
  const BenchTiming even = Summarize("s", "d", {10, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  EXPECT_DOUBLE_EQ(even.median_ms, 5.5);
  EXPECT_DOUBLE_EQ(even.p90_ms, 9);  // rank 9 of 10
  EXPECT_DOUBLE_EQ(Summarize("s", "d", {7}).p90_ms, 7);
  EXPECT_THROW(Summarize("s", "d", {}), Error);
}

TEST(BenchRegistry, RunsSetupOnceThenWarmUpAndTimedRepetitions) {
  int setups = 0, runs = 0;
  const BenchStage stage{"count", "counts calls", [&] {
                           ++setups;
                           return [&] { ++runs; };
                         }};
  const BenchTiming t = RunBenchStage(stage, 4);
  EXPECT_EQ(setups, 1);
  EXPECT_EQ(runs, 5);
  EXPECT_EQ(t.repetitions, 4);
  EXPECT_GE(t.median_ms, t.min_ms);
  EXPECT_GE(t.p90_ms, t.median_ms);
  EXPECT_THROW(RunBenchStage(stage, 0), Error);
}

TEST(BenchRegistry, StageErrorsPropagate) {
  const BenchStage failing{"bad", "", [] { return [] { throw Error("stage broke"); }; }};
  EXPECT_THROW(RunBenchStage(failing, 1), Error);
}

TEST(BenchRegistry, FormatsTableAndJson) {
  const std::vector<BenchTiming> timings = {Summarize("render.x", "desc x", {2, 4, 6}),
                                            Summarize("geometry.longer_name", "desc y", {1})};
  const std::string table = FormatBenchTable(timings);
  EXPECT_NE(table.find("median ms"), std::string::npos);
  EXPECT_NE(table.find("render.x"), std::string::npos);
  EXPECT_NE(table.find("4.000"), std::string::npos);
  EXPECT_NE(table.find("desc y"), std::string::npos);
  const nlohmann::json j = BenchJson(timings);
  EXPECT_EQ(j["unit"], "ms");
  ASSERT_EQ(j["stages"].size(), 2u);
  EXPECT_EQ(j["stages"][0]["name"], "render.x");
  EXPECT_DOUBLE_EQ(j["stages"][0]["median_ms"].get<double>(), 4.0);
  EXPECT_EQ(j["stages"][0]["repetitions"], 3);
  EXPECT_DOUBLE_EQ(j["stages"][1]["p90_ms"].get<double>(), 1.0);
}

TEST(BenchRegistry, BuiltInStagesRegisterAndRun) {
  BenchRegistry registry;
  RegisterRenderBenchStages(registry);
  RegisterGeometryBenchStages(registry);
  const BenchStage& mask = registry.Find("render.mask_642_views_128px");
  EXPECT_EQ(RunBenchStage(mask, 1).repetitions, 1);
  EXPECT_NO_THROW(registry.Find("geometry.obb_10k_points"));
}

}  // namespace
}  // namespace spatialpin::bench

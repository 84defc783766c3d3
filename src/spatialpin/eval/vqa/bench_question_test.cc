#include "spatialpin/eval/vqa/bench_question.h"

#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include <gmock/gmock.h>

#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::vqa {
namespace {
namespace fs = std::filesystem;

using spatialpin::testing::ErrorOf;
using ::testing::AllOf;
using ::testing::HasSubstr;

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

class ReadBenchmark : public spatialpin::testing::TempDirTest {};

TEST_F(ReadBenchmark, AllAnswerTypesAndFrameResolution) {
  fs::create_directories(dir_ / "scene_0000");
  fs::create_directories(dir_ / "pairs" / "a");
  Write(dir_ / "scene_0000" / "questions.jsonl",
        R"({"id":"s/0","frames":["scene_0000"],"category":"IaOR","kind":"qualitative","template":"left_of","question":"q?","objects":[0,1],"answer":{"type":"yes_no","value":true}}
{"id":"s/1","frames":["scene_0000"],"category":"IaAD","kind":"quantitative","template":"distance","question":"q?","answer":{"type":"number","value":12,"unit":"cm"}}

{"id":"s/2","frames":["scene_0000"],"category":"IaAD","kind":"quantitative","template":"tilt_angle","question":"q?","answer":{"type":"number","value":30,"unit":"deg"}}
{"id":"s/3","frames":["scene_0000"],"category":"IaOR","kind":"qualitative","template":"bigger","question":"q?","answer":{"type":"object","value":2}}
{"id":"s/4","frames":["scene_0000"],"category":"IaOR","kind":"qualitative","template":"not_upright","question":"q?","answer":{"type":"objects","value":[1,3]}}
{"id":"s/5","frames":["scene_0000"],"category":"IaOR","kind":"qualitative","template":"count","question":"q?","answer":{"type":"count","value":4}}
)");
  const auto qs = vqa::ReadBenchmark(dir_);  // a synth dataset folder
  ASSERT_EQ(qs.size(), 6u);
  EXPECT_EQ(qs[0].frames[0], dir_ / "scene_0000");  // resolved one level up
  EXPECT_TRUE(qs[0].truth.yes);
  EXPECT_EQ(qs[0].objects, (std::vector<int>{0, 1}));
  EXPECT_NEAR(qs[1].truth.value_si, 0.12, 1e-12);
  EXPECT_EQ(qs[2].truth.dimension, Dimension::kAngle);
  EXPECT_NEAR(qs[2].truth.value_si, std::numbers::pi / 6, 1e-12);
  EXPECT_EQ(qs[3].truth.object, 2);
  EXPECT_EQ(qs[4].truth.objects, (std::vector<int>{1, 3}));
  EXPECT_EQ(qs[5].truth.count, 4);
  // Round trip through the writer.
  const auto j = ToJson(qs[1], {"scene_0000"});
  EXPECT_DOUBLE_EQ(j["answer"]["value"].get<double>(), 12);
  EXPECT_EQ(j["answer"]["unit"], "cm");

  Write(dir_ / "pairs" / "bench.jsonl",
        R"({"id":"p/0","frames":["a","b"],"category":"IrSD","kind":"qualitative","template":"moved","question":"q?","answer":{"type":"direction","value":"left"}})");
  const auto pairs = vqa::ReadBenchmark(dir_ / "pairs" / "bench.jsonl");
  EXPECT_EQ(pairs[0].frames[0], dir_ / "pairs" / "a");
  EXPECT_EQ(pairs[0].truth.direction, "left");
}

TEST_F(ReadBenchmark, ErrorsNameFileLineAndField) {
  const fs::path f = dir_ / "b.jsonl";
  Write(f, "{\"id\":\"x\"}\n");
  EXPECT_THAT(ErrorOf([&] { vqa::ReadBenchmark(f); }), AllOf(HasSubstr("b.jsonl:1"), HasSubstr("frames")));
  Write(f, R"({"id":"x","frames":["a"],"category":"IaAD","kind":"quantitative","template":"t","question":"q","answer":{"type":"number","value":1,"unit":"parsec"}})");
  EXPECT_THAT(ErrorOf([&] { vqa::ReadBenchmark(f); }), AllOf(HasSubstr("b.jsonl:1"), HasSubstr("answer.unit"), HasSubstr("parsec")));
  Write(f, "\n{not json\n");
  EXPECT_THAT(ErrorOf([&] { vqa::ReadBenchmark(f); }), AllOf(HasSubstr("b.jsonl:2"), HasSubstr("not JSON")));
  Write(f, R"({"id":"x","frames":["a"],"category":"IaAD","kind":"quantitative","template":"t","question":"q","answer":{"type":"yes_no","value":true}})");
  EXPECT_THAT(ErrorOf([&] { vqa::ReadBenchmark(f); }), AllOf(HasSubstr("b.jsonl:1"), HasSubstr("needs a number")));
  EXPECT_THAT(ErrorOf([&] { vqa::ReadBenchmark(dir_ / "missing.jsonl"); }), AllOf(HasSubstr("missing.jsonl"), HasSubstr("no such")));
  EXPECT_THAT(ErrorOf([&] { vqa::ReadBenchmark(dir_); }), HasSubstr("questions.jsonl"));
}

TEST_F(ReadBenchmark, ReadsAnyJsonLinesAndNamesTheBadLine) {
  const fs::path f = dir_ / "any.jsonl";
  Write(f, "{\"frame\": \"a\"}\n\n[1, 2]\n");
  const auto records = vqa::ReadJsonLines(f);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0]["frame"], "a");
  EXPECT_EQ(records[1][1], 2);
  Write(f, "{}\nnot json\n");
  EXPECT_THAT(ErrorOf([&] { vqa::ReadJsonLines(f); }), AllOf(HasSubstr("any.jsonl:2"), HasSubstr("not JSON")));
  EXPECT_THAT(ErrorOf([&] { vqa::ReadJsonLines(dir_ / "none.jsonl"); }), HasSubstr("none.jsonl: cannot open"));
}

}  // namespace
}  // namespace spatialpin::vqa

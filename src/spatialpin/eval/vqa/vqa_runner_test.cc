#include "spatialpin/eval/vqa/vqa_runner.h"

#include <atomic>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::vqa {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

BenchQuestion Q(const std::string& id, const std::string& frame, GroundTruth truth) {
  BenchQuestion q;
  q.id = id;
  q.frames = {frame};
  q.category = truth.type == GroundTruth::Type::kNumber ? "IaAD" : "IaOR";
  q.kind = truth.type == GroundTruth::Type::kNumber ? "quantitative" : "qualitative";
  q.family = "f";
  q.question = id;
  q.truth = truth;
  return q;
}

class VqaRunnerTest : public spatialpin::testing::TempDirTest {};

TEST_F(VqaRunnerTest, EachSceneOnceFailuresStayLocal) {
  GroundTruth yes{GroundTruth::Type::kYesNo};
  yes.yes = true;
  GroundTruth length{GroundTruth::Type::kNumber};
  length.value_si = 0.5;
  const std::vector<BenchQuestion> qs = {Q("a/0", "a", yes), Q("a/1", "a", length), Q("bad/0", "bad", yes),
                                         Q("a/2", "a", yes), Q("a/3", "a", length)};
  std::atomic<int> provided{0};
  const SceneProvider provider = [&](const fs::path& frame) {
    ++provided;
    if (frame == "bad") throw Error("bad/rgb.png: not an image");
    Scene s;
    SceneObject o;
    o.id = 3;
    o.name = "mug";
    s.objects.push_back(o);
    return s;
  };
  const Answerer answerer = [](const BenchQuestion& q, const std::vector<const Scene*>& scenes) -> std::string {
    EXPECT_EQ(scenes.size(), 1u);
    if (q.id == "a/2") throw Error("VLM stage 'answer': timed out");
    return q.Quantitative() ? "about 55 cm" : "Yes.";
  };
  const VqaRun run = RunVqa(qs, provider, answerer, {.jobs = 2});
  EXPECT_EQ(provided.load(), 2);  // "a" once, "bad" once
  ASSERT_EQ(run.results.size(), 5u);
  EXPECT_TRUE(run.results[0].scored.score.correct);
  EXPECT_NEAR(*run.results[1].scored.score.ratio, 1.1, 1e-12);
  EXPECT_THAT(run.results[2].error, HasSubstr("not an image"));
  EXPECT_FALSE(run.results[2].scored.score.correct);
  EXPECT_THAT(run.results[3].error, HasSubstr("timed out"));
  EXPECT_TRUE(run.results[4].scored.score.ratio);
  const GroupMetrics& all = run.summary.groups.at("all");
  EXPECT_EQ(all.qualitative, 3);
  EXPECT_EQ(all.qualitative_correct, 1);
  EXPECT_EQ(all.with_number, 2);

  WriteVqaRun(run, dir_ / "out", "test", {{"answerer", "test"}});
  for (const char* f : {"results.jsonl", "scenes.jsonl", "summary.json", "summary.md"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  const auto summary = ReadJsonFile(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["config"]["answerer"], "test");
  EXPECT_EQ(summary["metrics"]["all"]["questions"], 5);
  std::ifstream in(dir_ / "out" / "results.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["id"] == "bad/0") EXPECT_THAT(j["error"].get<std::string>(), HasSubstr("not an image"));
    ++lines;
  }
  EXPECT_EQ(lines, 5);
}

}  // namespace
}  // namespace spatialpin::vqa

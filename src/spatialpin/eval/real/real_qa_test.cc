#include "spatialpin/eval/real/real_qa.h"

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/eval/real/sunrgbd_import.h"
#include "spatialpin/eval/real/ycbv_import.h"
#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::real {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using json = nlohmann::json;

class RealQa : public spatialpin::testing::TempDirTest {
 protected:
  // A level camera: world = (x, z, -y) of camera coordinates.
  static json LevelGt() {
    const json world = {{1, 0, 0, 0}, {0, 0, 1, 0}, {0, -1, 0, 0}, {0, 0, 0, 1}};
    const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
    const auto box = [](int id, const std::string& name, json center, json axes, json size, double tilt_deg) {
      return json{{"id", id},
                  {"name", name},
                  {"shape", "box"},
                  {"confidence", "exact"},
                  {"center_camera", center},
                  {"axes", axes},
                  {"size_world_axes_m", size},
                  {"tilt_from_vertical_deg", tilt_deg}};
    };
    json objects = {
        box(1, "red box", {-0.2, 0.0, 1.0}, {{"x", {1, 0, 0}}, {"y", {0, 1, 0}}, {"z", {0, 0, 1}}}, {0.1, 0.2, 0.3}, 0),
        // Leaning 30 degrees toward the camera.
        box(2, "blue can", {0.2, -0.05, 1.3}, {{"x", {1, 0, 0}}, {"y", {0, c, s}}, {"z", {0, -s, c}}},
            {0.06, 0.06, 0.12}, 30),
        // A position and sorted extents only.
        {{"id", 3},
         {"name", "drill"},
         {"confidence", "derived"},
         {"center_camera", {0.0, 0.05, 0.8}},
         {"size_m", {0.19, 0.16, 0.12}}},
        box(4, "chair", {0.5, 0, 2}, {{"x", {1, 0, 0}}, {"y", {0, 1, 0}}, {"z", {0, 0, 1}}}, {0.5, 0.5, 0.9}, 0),
        box(5, "chair", {-0.5, 0, 2}, {{"x", {1, 0, 0}}, {"y", {0, 1, 0}}, {"z", {0, 0, 1}}}, {0.5, 0.5, 0.9}, 0)};
    return {{"schema", "spatialpin-real-gt/1"},
            {"scene", "level"},
            {"world_from_camera", {{"matrix", world}}},
            {"objects", objects}};
  }
  void WriteGt(const std::string& frame, const json& gt) {
    fs::create_directories(dir_ / "frames" / frame);
    WriteJsonFileAtomic(dir_ / "frames" / frame / "gt.json", gt);
  }
};

TEST_F(RealQa, AsksWhatTheGroundTruthKnowsAndNothingElse) {
  WriteGt("level", LevelGt());
  const QaBenchmarkSummary summary = WriteQaBenchmark(dir_ / "frames", dir_ / "qa", 7);
  ASSERT_EQ(summary.frames.size(), 1u);
  ASSERT_EQ(summary.skipped.size(), 2u);
  EXPECT_THAT(summary.skipped[0], HasSubstr("'chair'"));

  const std::vector<vqa::BenchQuestion> questions = vqa::ReadBenchmark(dir_ / "qa" / "bench.jsonl");
  ASSERT_EQ(static_cast<int>(questions.size()), summary.questions);
  std::map<std::string, int> families;
  for (const auto& q : questions) {
    ASSERT_EQ(q.frames.size(), 1u);
    EXPECT_TRUE(fs::equivalent(q.frames[0], dir_ / "frames" / "level")) << q.frames[0];
    EXPECT_THAT(q.question, ::testing::Not(HasSubstr("chair")));
    ++families[q.family];
    const bool about_drill = std::find(q.objects.begin(), q.objects.end(), 3) != q.objects.end();
    if (about_drill) {
      // The drill's orientation is unknown: only its position and volume are asked about.
      EXPECT_THAT((std::set<std::string>{"left_of", "behind", "above", "bigger", "distance"}),
                  ::testing::Contains(q.family))
          << q.question;
    }
    if (q.family == "distance" && q.objects == std::vector<int>{1, 2}) {
      // world centres (-0.2, 1.0, 0) and (0.2, 1.3, 0.05)
      EXPECT_NEAR(q.truth.value_si, std::sqrt(0.16 + 0.09 + 0.0025), 1e-9);
    }
    if (q.family == "tilt_angle") {
      EXPECT_EQ(q.objects, std::vector<int>{2});
      EXPECT_NEAR(q.truth.value_si, std::numbers::pi / 6, 1e-9);
    }
    if (q.family == "height_of" && q.objects == std::vector<int>{1}) EXPECT_NEAR(q.truth.value_si, 0.3, 1e-12);
    if (q.family == "left_of" && q.truth.type == vqa::GroundTruth::Type::kObject) {
      // Of any pair, the more-left object: the red box (x -0.2) beats both.
      if (std::find(q.objects.begin(), q.objects.end(), 1) != q.objects.end()) EXPECT_EQ(q.truth.object, 1);
    }
  }
  EXPECT_EQ(families["distance"], 3);
  EXPECT_EQ(families["width_of"], 2);  // not the drill
  EXPECT_EQ(families["tilt_angle"], 1);
  EXPECT_EQ(families["angle_between"], 1);  // red box vs blue can: 30 degrees

  // The drill's questions say how far to trust them.
  const std::string text = ReadFileBytes(dir_ / "qa" / "bench.jsonl");
  for (size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    const json line = json::parse(text.substr(start, end - start));
    const auto ids = line["objects"].get<std::vector<int>>();
    const bool about_drill = std::find(ids.begin(), ids.end(), 3) != ids.end();
    EXPECT_EQ(line.contains("confidence"), about_drill) << line.dump();
    if (about_drill) EXPECT_EQ(line["confidence"], "derived");
  }
}

TEST_F(RealQa, TheSeedDrawsThePhrasingsNotTheAnswers) {
  WriteGt("level", LevelGt());
  WriteQaBenchmark(dir_ / "frames", dir_ / "a", 1);
  WriteQaBenchmark(dir_ / "frames", dir_ / "b", 1);
  WriteQaBenchmark(dir_ / "frames", dir_ / "c", 2);
  EXPECT_EQ(ReadFileBytes(dir_ / "a" / "bench.jsonl"), ReadFileBytes(dir_ / "b" / "bench.jsonl"));
  EXPECT_NE(ReadFileBytes(dir_ / "a" / "bench.jsonl"), ReadFileBytes(dir_ / "c" / "bench.jsonl"));
}

TEST_F(RealQa, BadGroundTruthIsNamed) {
  json no_gravity = LevelGt();
  no_gravity.erase("world_from_camera");
  WriteGt("a", no_gravity);
  testing::ExpectErrorNaming([&] { WriteQaBenchmark(dir_ / "frames" / "a", dir_ / "qa", 1); },
                             dir_ / "frames" / "a" / "gt.json", "world_from_camera");
  json synth = LevelGt();
  synth["schema"] = "spatialpin-synth-gt/1";
  WriteGt("b", synth);
  testing::ExpectErrorNaming([&] { ReadFrameQaObjects(dir_ / "frames" / "b" / "gt.json"); },
                             dir_ / "frames" / "b" / "gt.json", "schema");
  json no_size = LevelGt();
  no_size["objects"][2].erase("size_m");
  WriteGt("c", no_size);
  testing::ExpectErrorNaming([&] { ReadFrameQaObjects(dir_ / "frames" / "c" / "gt.json"); },
                             dir_ / "frames" / "c" / "gt.json", "objects[2].size_m");
  testing::ExpectErrorNaming([&] { WriteQaBenchmark(dir_ / "nowhere", dir_ / "qa", 1); }, dir_ / "nowhere",
                             "no gt.json");
  EXPECT_FALSE(fs::exists(dir_ / "qa" / "bench.jsonl"));
}

// On the real samples in ../shared/data/real/ (absent in a user's clone).
const fs::path kReal = fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real";

TEST_F(RealQa, BuildsValidQuestionsFromTheRealFrames) {
  if (!fs::exists(kReal / "ycbv-scene50-im629") || !fs::exists(kReal / "sunrgbd-4frames"))
    GTEST_SKIP() << kReal << " is absent (../shared is not part of a user's clone)";
  WriteImportedFrames(ImportYcbv(kReal / "ycbv-scene50-im629"), dir_ / "ycbv");
  WriteImportedFrames(ImportSunrgbd(kReal / "sunrgbd-4frames"), dir_ / "sun");

  const QaBenchmarkSummary ycbv = WriteQaBenchmark(dir_ / "ycbv", dir_ / "qa_ycbv", 1);
  const auto yq = vqa::ReadBenchmark(dir_ / "qa_ycbv" / "bench.jsonl");
  ASSERT_EQ(static_cast<int>(yq.size()), ycbv.questions);
  ASSERT_GT(yq.size(), 5u);
  // The dataset's own pair table (derived/objects_gt.json): the cracker box
  // (2) is left of the mustard bottle (5) in the image, 20.8 cm apart.
  int checked = 0;
  for (const auto& q : yq) {
    EXPECT_TRUE(fs::exists(q.frames[0] / "rgb.png")) << q.frames[0];
    if (q.family == "distance") {
      EXPECT_NEAR(q.truth.value_si, 0.20825, 5e-4);
      ++checked;
    }
    if (q.family == "left_of" && q.truth.type == vqa::GroundTruth::Type::kObject) {
      EXPECT_EQ(q.truth.object, 2);
      ++checked;
    }
    if (q.family == "left_of" && q.truth.type == vqa::GroundTruth::Type::kYesNo) {
      const bool says_left = q.question.find("left") != std::string::npos;
      EXPECT_EQ(q.truth.yes, says_left == (q.objects.front() == 2)) << q.question;
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);

  const QaBenchmarkSummary sun = WriteQaBenchmark(dir_ / "sun", dir_ / "qa_sun", 1);
  EXPECT_EQ(sun.frames.size(), 4u);
  const auto sq = vqa::ReadBenchmark(dir_ / "qa_sun" / "bench.jsonl");
  ASSERT_EQ(static_cast<int>(sq.size()), sun.questions);
  std::set<std::string> frames, categories;
  for (const auto& q : sq) {
    frames.insert(q.frames[0].filename().string());
    categories.insert(q.category);
    EXPECT_TRUE(fs::exists(q.frames[0] / "gt.json")) << q.frames[0];
  }
  EXPECT_EQ(frames.size(), 4u);
  EXPECT_EQ(categories, (std::set<std::string>{"IaAD", "IaOR"}));
}

}  // namespace
}  // namespace spatialpin::real

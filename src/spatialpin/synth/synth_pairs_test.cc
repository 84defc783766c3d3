// Pairs of changed scenes: the ground truth agrees with the generator's
// poses, the comparison recovers it from oracle scenes, and the IrSD answers
// computed from those match the written answers.
#include "spatialpin/synth/synth_pairs.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "spatialpin/reason/answer_parse.h"
#include "spatialpin/reason/change_answers.h"
#include "spatialpin/reason/scene_compare.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"
#include "spatialpin/util/units.h"

namespace spatialpin::synth {
namespace {
namespace fs = std::filesystem;


SynthOptions PairOptions() {
  SynthOptions o;
  o.width = 320;
  o.height = 240;
  return o;
}

// The scene a perfect reconstruction would give: the generator's truth.
Scene OracleScene(const GeneratedScene& g) {
  Scene s;
  s.world_from_camera = g.scene.world_from_camera;
  s.frame_source = "support-plane";
  SupportPlane plane;
  plane.height_world = g.scene.table_z;
  s.support_plane = plane;
  for (size_t k = 0; k < g.truth.size(); ++k) {
    SceneObject o;
    o.id = g.truth[k].id;
    o.name = g.scene.objects[k].name;
    o.ok = true;
    o.world_from_object = Rigid3(g.truth[k].axes_world, g.truth[k].center_world);
    o.size_m = g.truth[k].size_m;
    o.tilt_rad = g.truth[k].tilt_rad;
    s.objects.push_back(o);
  }
  return s;
}

// Whether a geometric answer agrees with a questions.jsonl answer.
bool Agrees(const ChangeAnswer& a, const nlohmann::json& truth) {
  const std::string type = truth["type"];
  if (type == "yes_no") return a.yes && *a.yes == truth["value"].get<bool>();
  if (type == "object") return a.object_id && *a.object_id == truth["value"].get<int>();
  if (type == "count") return a.count && *a.count == truth["value"].get<int>();
  if (type == "direction") return ParseDirection(a.text) == truth["value"].get<std::string>();
  if (type == "objects") {
    std::vector<int> ids = a.object_ids, want = truth["value"].get<std::vector<int>>();
    std::sort(ids.begin(), ids.end());
    std::sort(want.begin(), want.end());
    return a.type == "objects" && ids == want;
  }
  if (!a.number) return false;
  const double value = truth["unit"] == "deg" ? *a.number / kDeg : *a.number;
  const double want = truth["value"].get<double>();
  return std::abs(value - want) <= std::max(0.1 * want, truth["unit"] == "deg" ? 1.0 : 0.005);
}

TEST(GeneratePair, TruthFollowsTheGeneratorsPoses) {
  for (int index = 0; index < 4; ++index) {
    const GeneratedPair p = GeneratePair(5, index, PairOptions());
    const size_t n = p.motions.size();
    ASSERT_GE(n, 3u);
    ASSERT_EQ(p.b.truth.size(), n);
    int moved = 0;
    for (size_t k = 0; k < n; ++k) {
      const ObjectMotion& m = p.motions[k];
      const Eigen::Vector3d b_in_a = p.world_a_from_world_b * p.b.truth[k].center_world;
      EXPECT_LT((b_in_a - p.a.truth[k].center_world - m.translation_m).norm(), 1e-9) << index << "/" << k;
      EXPECT_EQ(p.a.scene.objects[k].name, p.b.scene.objects[k].name);
      if (!m.moved) {
        EXPECT_EQ(m.yaw_rad, 0);
        EXPECT_NEAR(m.tilt_b_rad, m.tilt_a_rad, 1e-9);
      } else {
        ++moved;
        EXPECT_GE(m.translation_m.norm(), 0.07) << index << "/" << k;
      }
    }
    EXPECT_GE(moved, 1);
    EXPECT_LE(moved, static_cast<int>(n - 1) / 2 > 0 ? static_cast<int>(n - 1) / 2 : 1);
    // Both frames are camera-centred and gravity-aligned; the camera turned 5..15 degrees.
    EXPECT_LT(p.b.scene.world_from_camera.translation.norm(), 1e-12);
    const double yaw = std::abs(YawOf(p.world_a_from_world_b.RotationMatrix())) / kDeg;
    EXPECT_GE(yaw, 5 - 1e-9);
    EXPECT_LE(yaw, 15 + 1e-9);
    EXPECT_LT(p.world_a_from_world_b.RotationMatrix().col(2).head<2>().norm(), 1e-12);  // a turn about z only
    EXPECT_NEAR(p.b.scene.table_z, p.a.scene.table_z - p.world_a_from_world_b.translation.z(), 1e-12);
  }
}

TEST(GeneratePair, SameSeedSameChanges) {
  const auto a = ChangesJson(GeneratePair(3, 1, PairOptions())).dump();
  EXPECT_EQ(a, ChangesJson(GeneratePair(3, 1, PairOptions())).dump());
  EXPECT_NE(a, ChangesJson(GeneratePair(4, 1, PairOptions())).dump());
}

TEST(GeneratePair, OracleComparisonRecoversTheChangesAndAnswersEveryQuestion) {
  int questions = 0, correct = 0;
  for (int index = 0; index < 5; ++index) {
    const GeneratedPair p = GeneratePair(11, index, PairOptions());
    const SceneChange c = CompareScenes(OracleScene(p.a), OracleScene(p.b));
    EXPECT_EQ(c.camera.source, "static-objects") << index;
    EXPECT_LT((c.camera.world_a_from_world_b.translation - p.world_a_from_world_b.translation).norm(), 1e-6) << index;
    EXPECT_LT(AngleBetween(c.camera.world_a_from_world_b.rotation, p.world_a_from_world_b.rotation), 1e-6) << index;
    for (size_t k = 0; k < p.motions.size(); ++k) {
      const ObjectMotion& m = p.motions[k];
      const ObjectChange& o = *c.FindByIdA(m.id);
      EXPECT_LT((o.translation_m - m.translation_m).norm(), 1e-6) << index << "/" << k;
      EXPECT_EQ(o.static_inlier, !m.moved) << index << "/" << k;
      if (m.yaw_observable && m.tilt_b_rad < 5 * kDeg && m.tilt_a_rad < 5 * kDeg)
        EXPECT_NEAR(std::remainder(o.yaw_rad - m.yaw_rad, m.yaw_period_rad), 0, 1e-6) << index << "/" << k;
    }
    for (const auto& q : GeneratePairQuestions(p, 99)) {
      EXPECT_EQ(q["category"], "IrSD");
      EXPECT_EQ(q["frames"], nlohmann::json({p.name + "/a", p.name + "/b"}));
      const ChangeAnswer a = AnswerChangeQuestion(c, q["question"]);
      ++questions;
      correct += Agrees(a, q["answer"]);
      EXPECT_TRUE(Agrees(a, q["answer"])) << q.dump() << "\n -> " << a.text << " (" << a.evidence << ")";
    }
  }
  EXPECT_GT(questions, 50);
  EXPECT_EQ(correct, questions);
}

class WriteSynthPairsTest : public testing::TempDirTest {};

TEST_F(WriteSynthPairsTest, WritesTwoSceneFoldersChangesAndQuestionsPerPair) {
  const fs::path out = dir_ / "pairs";
  const auto index = WriteSynthPairs(out, 2, 7, PairOptions(), false, 1);
  EXPECT_EQ(index["kind"], "pairs");
  ASSERT_EQ(index["scenes"].size(), 2u);
  for (const char* pair : {"pair_0000", "pair_0001"}) {
    for (const char* frame : {"a", "b"}) {
      const Frame f = LoadFrame(out / pair / frame);
      EXPECT_FALSE(f.masks.empty());
      EXPECT_TRUE(fs::exists(out / pair / frame / "gt.json"));
    }
    std::ifstream changes(out / pair / "changes.json");
    EXPECT_EQ(nlohmann::json::parse(changes)["schema"], kChangesSchema);
    std::ifstream lines(out / pair / "questions.jsonl");
    int n = 0;
    for (std::string line; std::getline(lines, line); ++n) EXPECT_EQ(nlohmann::json::parse(line)["category"], "IrSD");
    EXPECT_EQ(n, index["scenes"][pair == std::string("pair_0000") ? 0 : 1]["questions"].get<int>());
  }
  // The same seed with more threads writes the same bytes; a second run needs --force.
  const fs::path again = dir_ / "again";
  WriteSynthPairs(again, 2, 7, PairOptions(), false, 2);
  for (const char* file : {"pair_0001/changes.json", "pair_0001/questions.jsonl", "pair_0001/b/gt.json"}) {
    std::ifstream x(out / file), y(again / file);
    std::stringstream sx, sy;
    sx << x.rdbuf();
    sy << y.rdbuf();
    EXPECT_EQ(sx.str(), sy.str()) << file;
  }
  testing::ExpectErrorNaming([&] { WriteSynthPairs(out, 2, 7, PairOptions(), false, 1); }, out, "--force");
  EXPECT_NO_THROW(WriteSynthPairs(out, 1, 7, PairOptions(), true, 1));
  EXPECT_FALSE(fs::exists(out / "pair_0001"));
}

TEST(GeneratePair, TooFewObjectsIsAnError) {
  SynthOptions o = PairOptions();
  o.min_objects = 1;
  o.max_objects = 2;
  EXPECT_THAT(testing::ErrorOf([&] { GeneratePair(1, 0, o); }), ::testing::HasSubstr("at least 3 objects"));
}

}  // namespace
}  // namespace spatialpin::synth

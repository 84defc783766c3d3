#include "spatialpin/eval/scene_eval/scene_eval.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/synth/ground_truth.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/geometry/rigid3_json.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;


Eigen::Matrix3d Rot(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg * kDeg, axis.normalized()).toRotationMatrix();
}

nlohmann::json GtObjectJson(int id, const std::string& shape, const Rigid3& camera_from_object,
                            const Eigen::Vector3d& size, double tilt_deg) {
  return {{"id", id},
          {"name", shape + std::to_string(id)},
          {"shape", shape},
          {"center_camera", ToJson(camera_from_object.translation)},
          {"camera_from_object", ToJson(Eigen::MatrixXd(camera_from_object.Matrix()))},
          {"size_m", ToJson(size)},
          {"tilt_from_vertical_deg", tilt_deg}};
}

SceneObject PredObject(int id, const Rigid3& world_from_camera, const Rigid3& camera_from_object,
                       const Eigen::Vector3d& size, double tilt_deg) {
  SceneObject o;
  o.id = id;
  o.name = "pred" + std::to_string(id);
  o.ok = true;
  o.world_from_object = world_from_camera * camera_from_object;
  o.size_m = size;
  o.tilt_rad = tilt_deg * kDeg;
  return o;
}

// Ground truth and a prediction whose errors are known by construction. The
// prediction uses a different world frame (rotated and shifted) than the GT:
// the comparison is in the camera frame, so that must not matter.
struct Fixture {
  nlohmann::json gt;
  Scene pred;
};

Fixture MakeFixture() {
  const Rigid3 gt_world_from_camera(Rot(-100, {1, 0, 0}), Eigen::Vector3d::Zero());
  const Rigid3 pred_world_from_camera(Rot(-70, {1, 0.2, 0}), Eigen::Vector3d(0.3, -0.1, 1.2));
  const Rigid3 c0(Rot(25, {1, 2, 3}), Eigen::Vector3d(0.1, 0.05, 1.0));
  const Rigid3 c1(Rot(-40, {0, 1, 1}), Eigen::Vector3d(-0.2, 0.1, 1.3));
  const Rigid3 c2(Rot(70, {3, -1, 2}), Eigen::Vector3d(0.25, 0.0, 0.9));
  const Rigid3 c3(Rot(15, {1, 0, 0}), Eigen::Vector3d(0.0, 0.12, 1.1));
  const Rigid3 c4(Rot(5, {0, 0, 1}), Eigen::Vector3d(0.3, 0.1, 1.4));
  const Rigid3 c5(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 2));

  Fixture f;
  f.gt = {{"schema", "spatialpin-synth-gt/1"},
          {"scene", "scene_0001"},
          {"world_from_camera", {{"matrix", ToJson(Eigen::MatrixXd(gt_world_from_camera.Matrix()))}}},
          {"objects",
           {GtObjectJson(0, "box", c0, {0.2, 0.1, 0.05}, 5), GtObjectJson(1, "box", c1, {0.2, 0.1, 0.05}, 0),
            GtObjectJson(2, "box", c2, {0.3, 0.2, 0.1}, 0), GtObjectJson(3, "cylinder", c3, {0.08, 0.08, 0.2}, 15),
            GtObjectJson(4, "sphere", c4, {0.1, 0.1, 0.1}, 0), GtObjectJson(5, "box", c5, {0.1, 0.1, 0.1}, 0),
            GtObjectJson(6, "cone", c5, {0.1, 0.1, 0.1}, 0)}}};

  Scene& p = f.pred;
  p.camera = PinholeCamera::FromVerticalFov(1.0, 640, 480);
  p.world_from_camera = pred_world_from_camera;
  // 0: centre 1 cm off along camera x, width 10% too large, tilt 2 degrees off.
  p.objects.push_back(PredObject(0, pred_world_from_camera,
                                 Rigid3(c0.rotation, c0.translation + Eigen::Vector3d(0.01, 0, 0)),
                                 {0.22, 0.1, 0.05}, 7));
  // 1: the same box with its axes relabelled (90 degrees about local x swaps
  // y and z; sizes follow): no error at all.
  p.objects.push_back(PredObject(1, pred_world_from_camera,
                                 Rigid3(Eigen::Matrix3d(c1.RotationMatrix() * Rot(90, {1, 0, 0})), c1.translation),
                                 {0.2, 0.05, 0.1}, 0));
  // 2: turned 10 degrees about an arbitrary local axis.
  p.objects.push_back(PredObject(2, pred_world_from_camera,
                                 Rigid3(Eigen::Matrix3d(c2.RotationMatrix() * Rot(10, {0.3, -0.5, 0.8})), c2.translation),
                                 {0.3, 0.2, 0.1}, 0));
  // 3: cylinder spun 40 degrees about its own axis (invisible) and relabelled so
  // that its symmetry axis is the predicted x: no axis error.
  p.objects.push_back(PredObject(3, pred_world_from_camera,
                                 Rigid3(Eigen::Matrix3d(c3.RotationMatrix() * Rot(40, {0, 0, 1}) * Rot(90, {0, 1, 0})),
                                        c3.translation),
                                 {0.2, 0.08, 0.08}, 15));
  // 4: sphere, any rotation.
  p.objects.push_back(PredObject(4, pred_world_from_camera,
                                 Rigid3(Eigen::Matrix3d(c4.RotationMatrix() * Rot(33, {1, 1, 0})), c4.translation),
                                 {0.1, 0.1, 0.1}, 20));
  // 5 is absent (missing); 6 failed; 9 is not in the GT (extra).
  SceneObject failed;
  failed.id = 6;
  failed.name = "cone";
  failed.failure_reason = "template pose: no view matched";
  p.objects.push_back(failed);
  p.objects.push_back(PredObject(9, pred_world_from_camera, c5, {0.1, 0.1, 0.1}, 0));
  return f;
}

TEST(AxisError, SymmetriesAndKnownRotations) {
  const Eigen::Matrix3d r = Rot(37, {1, -2, 0.5});
  EXPECT_NEAR(*AxisErrorDeg(r, r, "box"), 0, 1e-6);
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(90, {0, 0, 1}), "box"), 0, 1e-6);
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(120, {1, 1, 1}), "box"), 0, 1e-6);  // cyclic x->y->z relabelling
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(10, {0, 0, 1}), "box"), 10, 1e-6);
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(90, {0, 0, 1}) * Rot(10, {1, 0, 0}), "box"), 10, 1e-6);
  EXPECT_NEAR(*AxisErrorDeg(r, Rot(10, {2, 1, 1}) * r, "box"), 10, 1e-6);  // also in the camera frame
  // 45 degrees about z is the farthest a z-rotation can get from a symmetry.
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(50, {0, 0, 1}), "box"), 40, 1e-6);
  // Round shapes: spinning about the symmetry axis is free, tipping it is not.
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(70, {0, 0, 1}), "cylinder"), 0, 1e-6);
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(12, {1, 1, 0}), "cone"), 12, 1e-6);
  EXPECT_NEAR(*AxisErrorDeg(r, r * Rot(90, {1, 0, 0}), "mug"), 0, 1e-6);  // symmetry axis now predicted y
  EXPECT_FALSE(AxisErrorDeg(r, r * Rot(50, {1, 0, 0}), "sphere").has_value());
}

TEST(Summarize, MedianP90Mean) {
  const Stat s = Summarize({5, 1, 4, 2, 3});
  EXPECT_EQ(s.count, 5);
  EXPECT_DOUBLE_EQ(s.median, 3);
  EXPECT_DOUBLE_EQ(s.p90, 4.6);  // 0.9 * 4 = 3.6 -> between 4 and 5
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(Summarize({1, 2, 3, 4}).median, 2.5);
  EXPECT_EQ(Summarize({}).count, 0);
}

TEST(SceneEval, KnownErrorsPerObject) {
  const Fixture f = MakeFixture();
  SceneEvalReport r;
  EvaluateScene(GroundTruthFromJson(f.gt, "gt.json"), &f.pred, r);
  Finalize(r);
  ASSERT_EQ(r.objects.size(), 7u);
  const ObjectEval& o0 = r.objects[0];
  EXPECT_EQ(o0.status, "ok");
  EXPECT_NEAR(o0.center_err_m, 0.01, 1e-9);
  EXPECT_NEAR(o0.size_rel_err[0], 0.1, 1e-9);
  EXPECT_NEAR(o0.size_rel_err[1], 0, 1e-12);
  EXPECT_NEAR(o0.size_rel_err_mean, 0.1 / 3, 1e-9);
  EXPECT_NEAR(*o0.axis_err_deg, 0, 1e-5);
  EXPECT_NEAR(*o0.tilt_err_deg, 2, 1e-9);

  const ObjectEval& o1 = r.objects[1];
  EXPECT_NEAR(o1.center_err_m, 0, 1e-9);
  EXPECT_NEAR(o1.size_rel_err.maxCoeff(), 0, 1e-12);
  EXPECT_NEAR(*o1.axis_err_deg, 0, 1e-5);

  EXPECT_NEAR(*r.objects[2].axis_err_deg, 10, 1e-5);
  EXPECT_NEAR(*r.objects[3].axis_err_deg, 0, 1e-5);
  EXPECT_NEAR(r.objects[3].size_rel_err.maxCoeff(), 0, 1e-12);
  EXPECT_FALSE(r.objects[4].axis_err_deg.has_value());
  EXPECT_FALSE(r.objects[4].tilt_err_deg.has_value());
  EXPECT_EQ(r.objects[5].status, "missing");
  EXPECT_EQ(r.objects[6].status, "failed");
  EXPECT_EQ(r.objects[6].reason, "template pose: no view matched");

  EXPECT_EQ(r.gt_objects, 7);
  EXPECT_EQ(r.ok, 5);
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.missing, 1);
  EXPECT_EQ(r.extra, 1);
  // Centre errors 0.01, 0, 0, 0, 0 -> median 0, p90 = 0.6 * 0.01.
  EXPECT_NEAR(r.center_err_m.median, 0, 1e-9);
  EXPECT_NEAR(r.center_err_m.p90, 0.006, 1e-9);
  // Axis errors 0, 0, 10, 0 (sphere skipped).
  EXPECT_EQ(r.axis_err_deg.count, 4);
  EXPECT_NEAR(r.axis_err_deg.mean, 2.5, 1e-5);
  EXPECT_EQ(r.size_rel_err.count, 15);
}

TEST(SceneEval, GroundTruthFromWorldPosesAndAxesAlone) {
  // No camera_from_object: the reader composes world_from_camera^-1 with the
  // world pose, or with the world axes and centre.
  Fixture f = MakeFixture();
  const Rigid3 wfc = RigidFromJson(JsonAt(f.gt, "gt")["world_from_camera"]["matrix"]);
  nlohmann::json& o0 = f.gt["objects"][0];
  const Rigid3 c0 = RigidFromJson(JsonAt(o0, "gt")["camera_from_object"]);
  o0.erase("camera_from_object");
  o0.erase("center_camera");
  o0["world_from_object"] = ToJson(Eigen::MatrixXd((wfc * c0).Matrix()));
  nlohmann::json& o2 = f.gt["objects"][2];
  const Rigid3 c2 = RigidFromJson(JsonAt(o2, "gt")["camera_from_object"]);
  o2.erase("camera_from_object");
  o2.erase("center_camera");
  const Rigid3 w2 = wfc * c2;
  const Eigen::Matrix3d r2 = w2.RotationMatrix();
  o2["center_world"] = ToJson(w2.translation);
  o2["axes"] = {{"x", ToJson(Eigen::Vector3d(r2.col(1)))}, {"y", ToJson(Eigen::Vector3d(r2.col(0)))},
                {"z", ToJson(Eigen::Vector3d(r2.col(2)))}};  // relabelled, even left-handed: lines count
  SceneEvalReport r;
  EvaluateScene(GroundTruthFromJson(f.gt, "gt.json"), &f.pred, r);
  EXPECT_NEAR(r.objects[0].center_err_m, 0.01, 1e-9);
  EXPECT_NEAR(*r.objects[0].axis_err_deg, 0, 1e-5);
  EXPECT_NEAR(r.objects[2].center_err_m, 0, 1e-9);
  EXPECT_NEAR(*r.objects[2].axis_err_deg, 10, 1e-5);
}

void ExpectGtError(const nlohmann::json& gt, const std::string& part) {
  try {
    GroundTruthFromJson(gt, "synth/scene_0001/gt.json");
    FAIL() << "no error, expected " << part;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("synth/scene_0001/gt.json"));
    EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

TEST(SceneEval, BadGroundTruthNamesFileAndField) {
  const Fixture f = MakeFixture();
  nlohmann::json gt = f.gt;
  gt["objects"][2].erase("size_m");
  ExpectGtError(gt, "objects[2].size_m' is missing");
  gt = f.gt;
  gt["objects"][1]["size_m"] = {0.1, 0, 0.1};
  ExpectGtError(gt, "objects[1].size_m' must be three positive extents");
  gt = f.gt;
  gt["objects"][0].erase("center_camera");
  gt["objects"][0].erase("camera_from_object");
  ExpectGtError(gt, "objects[0]' has no position");
  ExpectGtError(SceneToJson(f.pred), "were --gt and --pred swapped?");
  ExpectGtError({{"scene", "x"}}, "'objects' is missing");
}

TEST(SceneEval, DirectoryPairsPoolScenesAndReportMissingPredictions) {
  const fs::path root = fs::path(testing::TempDir()) / "scene_eval_dirs";
  fs::remove_all(root);
  const Fixture f = MakeFixture();
  for (const char* name : {"scene_0000", "scene_0001"}) {
    fs::create_directories(root / "gt" / name);
    nlohmann::json gt = f.gt;
    gt["scene"] = name;
    WriteJsonFileAtomic(root / "gt" / name / "gt.json", gt);
  }
  fs::create_directories(root / "gt" / "not_a_scene");  // no gt.json: ignored
  fs::create_directories(root / "pred" / "scene_0001");
  WriteSceneJson(f.pred, root / "pred" / "scene_0001" / "scene.json");

  const auto pairs = PairSceneDirs(root / "gt", root / "pred");
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].second, root / "pred" / "scene_0001" / "scene.json");
  const SceneEvalReport r = EvaluateScenePairs(pairs);
  EXPECT_EQ(r.scenes, (std::vector<std::string>{"scene_0000", "scene_0001"}));
  EXPECT_EQ(r.scenes_without_prediction, std::vector<std::string>{"scene_0000"});
  EXPECT_EQ(r.gt_objects, 14);
  EXPECT_EQ(r.missing, 7 + 1);
  EXPECT_EQ(r.ok, 5);

  const nlohmann::json j = ReportToJson(r);
  EXPECT_EQ(j["schema"], "spatialpin-scene-eval/1");
  EXPECT_EQ(j["counts"]["missing"], 8);
  EXPECT_NEAR(j["summary"]["axis_err_deg"]["mean"].get<double>(), 2.5, 1e-5);
  EXPECT_EQ(j["objects"][7]["scene"], "scene_0001");
  EXPECT_NEAR(j["objects"][7]["center_err_m"].get<double>(), 0.01, 1e-9);
  EXPECT_TRUE(j["objects"][11]["axis_err_deg"].is_null());  // the sphere

  const std::string text = ReportToText(r);
  EXPECT_THAT(text, HasSubstr("14 GT objects in 2 scene(s): 5 ok, 1 failed, 8 missing; 1 extra predicted"));
  EXPECT_THAT(text, HasSubstr("scenes without a prediction: scene_0000"));
  EXPECT_THAT(text, HasSubstr("the scene has no prediction"));

  EXPECT_THROW(PairSceneDirs(root / "pred", root / "gt"), Error);  // no gt.json under pred/
  // A malformed prediction is an error, not a silent "missing".
  std::ofstream(root / "pred" / "scene_0001" / "scene.json") << "{";
  EXPECT_THROW(EvaluateScenePairs(pairs), Error);
}

}  // namespace
}  // namespace spatialpin

namespace spatialpin {
namespace {

// The synth generator's own gt.json, against a prediction built from its world
// truth (assigned axes, sizes, tilt) shifted 1 cm along world x: pins the
// reader to the writer's real field names and frames.
TEST(SceneEval, ReadsTheSynthGeneratorsGroundTruth) {
  synth::SynthOptions options;
  options.width = 160;
  options.height = 120;
  options.min_objects = 4;
  options.max_objects = 6;
  int scored_axes = 0;
  for (int index = 0; index < 3; ++index) {
    const synth::GeneratedScene g = synth::GenerateScene(11, index, options);
    const nlohmann::json gt_json = synth::GroundTruthJson(g.scene, g.truth, options, 11);
    const GtScene gt = GroundTruthFromJson(nlohmann::json::parse(gt_json.dump()), "gt.json");
    ASSERT_EQ(gt.objects.size(), g.truth.size());
    Scene pred;
    pred.world_from_camera = g.scene.world_from_camera;
    for (const synth::ObjectTruth& t : g.truth) {
      SceneObject o;
      o.id = t.id;
      o.ok = true;
      o.world_from_object = Rigid3(t.axes_world, Eigen::Vector3d(t.center_world + Eigen::Vector3d(0.01, 0, 0)));
      o.size_m = t.size_m;
      o.tilt_rad = t.tilt_rad;
      pred.objects.push_back(o);
    }
    SceneEvalReport r;
    EvaluateScene(gt, &pred, r);
    Finalize(r);
    EXPECT_EQ(r.ok, static_cast<int>(g.truth.size()));
    for (const ObjectEval& e : r.objects) {
      EXPECT_NEAR(e.center_err_m, 0.01, 1e-9) << e.name;
      EXPECT_NEAR(e.size_rel_err.maxCoeff(), 0, 1e-9) << e.name;
      EXPECT_EQ(e.axis_err_deg.has_value(), e.shape != "sphere") << e.name;
      if (e.axis_err_deg) {
        EXPECT_NEAR(*e.axis_err_deg, 0, 1e-4) << e.name;
        ++scored_axes;
      }
      if (e.tilt_err_deg) EXPECT_NEAR(*e.tilt_err_deg, 0, 1e-9) << e.name;
    }
  }
  EXPECT_GT(scored_axes, 5);
}

}  // namespace
}  // namespace spatialpin

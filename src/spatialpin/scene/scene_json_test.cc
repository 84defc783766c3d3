#include "spatialpin/scene/scene_json.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

Scene MakeScene() {
  Scene s;
  s.frame_dir = "frames/kitchen";
  s.camera = PinholeCamera::FromVerticalFov(0.9, 640, 480);
  s.world_from_camera = Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(-1.3, Eigen::Vector3d::UnitX())),
                               Eigen::Vector3d(0, 0, 0.4));
  s.frame_source = "support-plane";
  s.support_plane = SupportPlane{Eigen::Vector3d(0, -0.96, -0.28), 0.4, -0.4, 5123};
  s.scene_min_m = {-0.8, 0.3, -0.4};
  s.scene_max_m = {0.9, 2.5, 0.7};

  SceneObject a;
  a.id = 0;
  a.name = "mug";
  a.description = "a red mug";
  a.ok = true;
  a.world_from_object = Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
                               Eigen::Vector3d(0.07, 1.0, 0.09));
  a.size_m = {0.1354, 0.0937, 0.095};
  a.tilt_rad = 0.12;
  a.mesh_source = "depth-lift";
  a.mesh_path = "meshes/obj_0.ply";
  a.template_match = {true, 17, Eigen::Vector3d(0, -0.6, 0.8), 0.7, 0.031, 642};
  a.scale_ratio = 1.07;
  a.scale_iterations = 3;
  a.mask_center_px = {331.5, 208.25};
  a.placement_depth_m = 1.02;

  SceneObject b;
  b.id = 4;
  b.name = "plate";
  b.ok = false;
  b.failure_reason = "segmentation: empty mask";
  s.objects = {a, b};
  return s;
}

TEST(SceneJson, RoundTripKeepsEveryField) {
  const Scene in = MakeScene();
  const Scene out = SceneFromJson(nlohmann::json::parse(SceneToJson(in).dump()), "mem");
  EXPECT_EQ(out.schema, kSceneSchema);
  EXPECT_EQ(out.frame_dir, in.frame_dir);
  EXPECT_TRUE(out.camera.K().isApprox(in.camera.K(), 1e-12));
  EXPECT_EQ(out.camera.width, 640);
  EXPECT_EQ(out.camera.height, 480);
  EXPECT_TRUE(out.world_from_camera.Matrix().isApprox(in.world_from_camera.Matrix(), 1e-12));
  EXPECT_EQ(out.frame_source, "support-plane");
  ASSERT_TRUE(out.support_plane.has_value());
  EXPECT_TRUE(out.support_plane->up_camera.isApprox(in.support_plane->up_camera));
  EXPECT_DOUBLE_EQ(out.support_plane->offset_camera, 0.4);
  EXPECT_DOUBLE_EQ(out.support_plane->height_world, -0.4);
  EXPECT_EQ(out.support_plane->inliers, 5123);
  EXPECT_EQ(out.scene_min_m, in.scene_min_m);
  EXPECT_EQ(out.scene_max_m, in.scene_max_m);
  ASSERT_EQ(out.objects.size(), 2u);

  const SceneObject& a = out.objects[0];
  const SceneObject& ia = in.objects[0];
  EXPECT_EQ(a.id, 0);
  EXPECT_EQ(a.name, "mug");
  EXPECT_EQ(a.description, "a red mug");
  EXPECT_TRUE(a.ok);
  EXPECT_TRUE(a.world_from_object.Matrix().isApprox(ia.world_from_object.Matrix(), 1e-12));
  EXPECT_EQ(a.size_m, ia.size_m);
  EXPECT_DOUBLE_EQ(a.tilt_rad, 0.12);
  EXPECT_EQ(a.mesh_source, "depth-lift");
  EXPECT_EQ(a.mesh_path, "meshes/obj_0.ply");
  EXPECT_TRUE(a.template_match.used);
  EXPECT_EQ(a.template_match.view_index, 17);
  EXPECT_EQ(a.template_match.view_direction, ia.template_match.view_direction);
  EXPECT_DOUBLE_EQ(a.template_match.inplane_rad, 0.7);
  EXPECT_DOUBLE_EQ(a.template_match.score, 0.031);
  EXPECT_EQ(a.template_match.views_scored, 642);
  EXPECT_DOUBLE_EQ(a.scale_ratio, 1.07);
  EXPECT_EQ(a.scale_iterations, 3);
  EXPECT_EQ(a.mask_center_px, ia.mask_center_px);
  EXPECT_DOUBLE_EQ(a.placement_depth_m, 1.02);

  const SceneObject& b = out.objects[1];
  EXPECT_EQ(b.id, 4);
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.failure_reason, "segmentation: empty mask");
}

TEST(SceneJson, WritesHumanFieldsAndRedundantPoseViews) {
  const Scene s = MakeScene();
  const nlohmann::json j = SceneToJson(s);
  EXPECT_EQ(j["schema"], "spatialpin-scene/1");
  EXPECT_NEAR(j["camera"]["fov_v_deg"].get<double>(), 0.9 * 180 / M_PI, 1e-9);
  const auto& o = j["objects"][0];
  EXPECT_EQ(o["status"], "ok");
  EXPECT_NEAR(o["tilt_deg"].get<double>(), 0.12 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(o["center_m"][1].get<double>(), 1.0, 1e-12);
  // axes.x is the first column of world_from_object's rotation.
  const Eigen::Matrix3d r = s.objects[0].world_from_object.RotationMatrix();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(o["axes"]["x"][i].get<double>(), r(i, 0), 1e-12);
    EXPECT_NEAR(o["axes"]["z"][i].get<double>(), r(i, 2), 1e-12);
  }
  const auto& q = j["world_from_camera"]["quaternion_wxyz"];
  EXPECT_NEAR(q[0].get<double>(), std::cos(-1.3 / 2), 1e-12);
  EXPECT_NEAR(q[1].get<double>(), std::sin(-1.3 / 2), 1e-12);
  EXPECT_NEAR(j["scene_size_m"]["size"][1].get<double>(), 2.2, 1e-12);
  EXPECT_EQ(j["objects"][1]["status"], "failed");
  EXPECT_TRUE(SceneToJson(Scene{})["support_plane"].is_null());
}

TEST(SceneJson, FileRoundTripIsAtomicAndLeavesNoTempFile) {
  const fs::path dir = fs::path(testing::TempDir()) / "scene_json_file_round_trip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "scene.json";
  WriteSceneJson(MakeScene(), path);
  WriteSceneJson(MakeScene(), path);  // replacing an existing file works too
  const Scene back = ReadSceneJson(path);
  EXPECT_EQ(back.objects.size(), 2u);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteSceneJson(MakeScene(), dir / "missing_folder" / "scene.json"), Error);
}

void ExpectReadError(const std::string& text, const std::string& field, const std::string& problem) {
  const fs::path path = fs::path(testing::TempDir()) / "bad_scene.json";
  {
    std::ofstream(path) << text;
  }
  try {
    ReadSceneJson(path);
    FAIL() << "no error for " << field;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(path.string()), HasSubstr(field), HasSubstr(problem)));
  }
}

TEST(SceneJson, MalformedFilesNameTheFileAndTheField) {
  ExpectReadError("{\"schema\": ", "not valid JSON", "parse");
  ExpectReadError("[1, 2]", "is not a scene", "object");

  nlohmann::json j = SceneToJson(MakeScene());
  nlohmann::json wrong = j;
  wrong["schema"] = "spatialpin-scene/0";
  ExpectReadError(wrong.dump(), "field 'schema'", "spatialpin-scene/0");

  wrong = j;
  wrong["objects"][0].erase("size_m");
  ExpectReadError(wrong.dump(), "field 'objects[0].size_m'", "missing");

  wrong = j;
  wrong["objects"][0]["size_m"] = {1, 2};
  ExpectReadError(wrong.dump(), "field 'objects[0].size_m'", "array of 3 numbers");

  wrong = j;
  wrong["objects"][0]["world_from_object"][0][0] = 2.0;
  ExpectReadError(wrong.dump(), "field 'objects[0].world_from_object'", "orthonormal");

  wrong = j;
  wrong["objects"][1]["status"] = "maybe";
  ExpectReadError(wrong.dump(), "field 'objects[1].status'", "\"ok\" or \"failed\"");

  wrong = j;
  wrong["objects"][1]["id"] = 0;
  ExpectReadError(wrong.dump(), "field 'objects[1].id'", "repeats object id 0");

  wrong = j;
  wrong["camera"]["K"][0][0] = -5;
  ExpectReadError(wrong.dump(), "field 'camera'", "focal");

  wrong = j;
  wrong["camera"]["width"] = "640";
  ExpectReadError(wrong.dump(), "field 'camera.width'", "integer");

  try {
    ReadSceneJson("/nonexistent/scene.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/scene.json"));
  }
}

TEST(SceneJson, FailedObjectNeedsOnlyIdNameStatusAndReason) {
  nlohmann::json j = SceneToJson(MakeScene());
  j["objects"][1] = {{"id", 4}, {"name", "plate"}, {"status", "failed"}, {"reason", "no mask"}};
  const Scene s = SceneFromJson(j, "mem");
  EXPECT_FALSE(s.objects[1].ok);
  EXPECT_EQ(s.objects[1].failure_reason, "no mask");
  j["objects"][1].erase("reason");
  EXPECT_THROW(SceneFromJson(j, "mem"), Error);
}

}  // namespace
}  // namespace spatialpin

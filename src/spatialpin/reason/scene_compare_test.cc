#include "spatialpin/reason/scene_compare.h"

#include <gtest/gtest.h>

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/reason/compare_test_scenes.h"

namespace spatialpin {
namespace {

using testing::BoxObject;
using testing::Deg;
using testing::Rz;

struct TwoViews {
  Scene a, b;
  Rigid3 world_a_from_world_b;
};

// Five boxes on a table 0.6 m below camera A. Between the images the camera
// turned 12 degrees counter-clockwise, moved and rose 5 cm, and looks 6
// degrees further down; object 2 slid 10 cm right and 5 cm away and turned
// 30 degrees counter-clockwise; object 4 tilted by 15 degrees in place.
TwoViews MakeSetup() {
  TwoViews s;
  const double table_a = -0.6;
  s.world_a_from_world_b = Rigid3(Rz(Deg(12)), Eigen::Vector3d(0.3, -0.1, 0.05));
  s.a = testing::EmptyScene(Deg(35), table_a);
  s.b = testing::EmptyScene(Deg(41), table_a - 0.05);
  struct Box {
    std::string name;
    Eigen::Vector3d center;
    double yaw;
    Eigen::Vector3d extents;
  };
  const std::vector<Box> boxes = {{"red box", {-0.3, 0.9, table_a + 0.05}, 0.2, {0.2, 0.1, 0.1}},
                                  {"green box", {0.0, 1.1, table_a + 0.10}, -0.4, {0.1, 0.3, 0.2}},
                                  {"blue box", {0.2, 0.8, table_a + 0.04}, 0.1, {0.25, 0.12, 0.08}},
                                  {"grey box", {0.4, 1.3, table_a + 0.06}, 0.0, {0.12, 0.12, 0.12}},
                                  {"pink box", {-0.1, 1.4, table_a + 0.09}, 0.3, {0.06, 0.1, 0.18}}};
  const Rigid3 world_b_from_world_a = s.world_a_from_world_b.Inverse();
  for (int k = 0; k < 5; ++k) {
    const Box& box = boxes[k];
    s.a.objects.push_back(BoxObject(k, box.name, box.center, Rz(box.yaw), box.extents));
    Eigen::Vector3d c = box.center;
    Eigen::Matrix3d r = Rz(box.yaw);
    if (k == 2) {
      c += Eigen::Vector3d(0.10, 0.05, 0);
      r = Rz(Deg(30)) * r;
    }
    if (k == 4) r = Eigen::AngleAxisd(Deg(15), Eigen::Vector3d::UnitX()).toRotationMatrix() * r;
    // In B's own world, as B's reconstruction reports it.
    s.b.objects.push_back(BoxObject(k, box.name, world_b_from_world_a * c,
                                    world_b_from_world_a.RotationMatrix() * r, box.extents));
  }
  return s;
}

TEST(CompareScenes, RecoversCameraMotionFromTheStaticMajority) {
  const TwoViews s = MakeSetup();
  const SceneChange c = CompareScenes(s.a, s.b);
  EXPECT_EQ(c.camera.source, "static-objects");
  EXPECT_EQ(c.camera.static_objects, 3);  // 0, 1, 3: object 2 moved, object 4 tilted
  EXPECT_LT((c.camera.world_a_from_world_b.translation - s.world_a_from_world_b.translation).norm(), 1e-9);
  EXPECT_LT(AngleBetween(c.camera.world_a_from_world_b.rotation, s.world_a_from_world_b.rotation), 1e-9);
  EXPECT_LT((c.camera.translation_m - Eigen::Vector3d(0.3, -0.1, 0.05)).norm(), 1e-9);
  EXPECT_NEAR(c.camera.yaw_rad, Deg(12), 1e-9);
  EXPECT_NEAR(c.camera.pitch_a_rad, Deg(35), 1e-9);
  EXPECT_NEAR(c.camera.pitch_b_rad, Deg(41), 1e-9);
  EXPECT_TRUE(c.camera.moved);
  // camera_a_from_camera_b maps B's camera centre to where camera A sees it.
  const Rigid3 world_a_from_camera_b = s.world_a_from_world_b * s.b.world_from_camera;
  EXPECT_LT((c.camera.camera_a_from_camera_b * Eigen::Vector3d::Zero() -
             s.a.world_from_camera.Inverse() * world_a_from_camera_b.translation).norm(), 1e-9);
}

TEST(CompareScenes, ObjectMotionWithAndWithoutTheCameraChange) {
  const TwoViews s = MakeSetup();
  const SceneChange c = CompareScenes(s.a, s.b);
  ASSERT_EQ(c.objects.size(), 5u);
  const ObjectChange& moved = *c.FindByIdA(2);
  EXPECT_LT((moved.translation_m - Eigen::Vector3d(0.10, 0.05, 0)).norm(), 1e-9);
  EXPECT_NEAR(moved.yaw_rad, Deg(30), 1e-9);
  EXPECT_DOUBLE_EQ(moved.yaw_period_rad, 3.14159265358979323846);
  EXPECT_TRUE(moved.moved);
  EXPECT_TRUE(moved.rotated);
  EXPECT_FALSE(moved.static_inlier);
  // Apparent motion: B's own coordinates minus A's, the camera's move included.
  EXPECT_LT((moved.apparent_translation_m - (s.b.objects[2].Center() - s.a.objects[2].Center())).norm(), 1e-12);
  EXPECT_GT((moved.apparent_translation_m - moved.translation_m).norm(), 0.1);
  EXPECT_NEAR(moved.apparent_yaw_rad, Deg(30 - 12), 1e-9);
  for (int k : {0, 1, 3}) {
    const ObjectChange& o = *c.FindByIdA(k);
    EXPECT_LT(o.Distance(), 1e-9) << k;
    EXPECT_NEAR(o.yaw_rad, 0, 1e-9) << k;
    EXPECT_FALSE(o.moved || o.rotated || o.tilt_changed) << k;
    EXPECT_TRUE(o.static_inlier) << k;
  }
  const ObjectChange& tilted = *c.FindByIdA(4);
  EXPECT_NEAR(tilted.TiltChange(), Deg(15), 1e-9);
  EXPECT_TRUE(tilted.tilt_changed);
  // Pair distances are the same in either frame.
  for (const auto& p : c.pairs) {
    const double before = (s.a.objects[p.id_a1].Center() - s.a.objects[p.id_a2].Center()).norm();
    EXPECT_NEAR(p.distance_a_m, before, 1e-12);
    if (p.id_a1 != 2 && p.id_a2 != 2) EXPECT_NEAR(p.distance_b_m, before, 1e-9);
  }
}

TEST(CompareScenes, YawOfBoxesIsKnownModuloTheirSymmetry) {
  Scene a = testing::EmptyScene(Deg(30), -0.5), b = testing::EmptyScene(Deg(30), -0.5);
  // An oblong box turned by 100 degrees: its axes repeat every 180, so -80 is reported;
  // a square box turned by 60: every 90 degrees, so -30.
  a.objects = {BoxObject(0, "oblong", {0, 1, -0.45}, Rz(0.1), {0.3, 0.1, 0.1}),
               BoxObject(1, "square", {0.3, 1, -0.45}, Rz(0.1), {0.1, 0.1, 0.1})};
  b.objects = {BoxObject(0, "oblong", {0, 1, -0.45}, Rz(0.1 + Deg(100)), {0.3, 0.1, 0.1}),
               BoxObject(1, "square", {0.3, 1, -0.45}, Rz(0.1 + Deg(60)), {0.1, 0.1, 0.1})};
  const SceneChange c = CompareScenes(a, b);
  EXPECT_NEAR(c.FindByIdA(0)->yaw_rad, Deg(-80), 1e-9);
  EXPECT_NEAR(c.FindByIdA(1)->yaw_rad, Deg(-30), 1e-9);
  EXPECT_NEAR(c.FindByIdA(1)->yaw_period_rad, Deg(90), 1e-12);
}

// A box object fitted to `mesh` (in its own frame) placed at rotation `r` and `center`.
SceneObject Solid(int id, const std::string& name, const Eigen::Vector3d& center, const Eigen::Matrix3d& r,
                  const Primitive& shape) {
  SceneObject o = BoxObject(id, name, center, r, shape.extents);
  o.mesh_world = shape.mesh;
  o.mesh_world.Transform(Sim3(Rigid3(r, center)));
  return o;
}

TEST(CompareScenes, ASolidOfRevolutionTurnsOnlyAsItsAxisDoes) {
  Scene a = testing::EmptyScene(Deg(30), -0.5), b = testing::EmptyScene(Deg(30), -0.5);
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(Deg(90), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d spin = Eigen::AngleAxisd(Deg(50), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // A sphere and a standing cylinder spun by 40 degrees: no turn to see. A lying cylinder
  // turned by 30 degrees about the vertical, and spun about its own axis.
  a.objects = {Solid(0, "ball", {0, 1, -0.45}, Rz(0), MakeSphere(0.05)),
               Solid(1, "can", {0.3, 1, -0.45}, Rz(0), MakeCylinder(0.04, 0.12)),
               Solid(2, "log", {-0.3, 1, -0.46}, lying, MakeCylinder(0.04, 0.2))};
  b.objects = {Solid(0, "ball", {0, 1, -0.45}, Rz(Deg(40)), MakeSphere(0.05)),
               Solid(1, "can", {0.3, 1, -0.45}, Rz(Deg(40)), MakeCylinder(0.04, 0.12)),
               Solid(2, "log", {-0.3, 1, -0.46}, Rz(Deg(30)) * lying * spin, MakeCylinder(0.04, 0.2))};
  const SceneChange c = CompareScenes(a, b);
  for (int id : {0, 1}) {
    EXPECT_TRUE(c.FindByIdA(id)->turn_invisible) << id;
    EXPECT_FALSE(c.FindByIdA(id)->rotated) << id;
    EXPECT_EQ(c.FindByIdA(id)->yaw_rad, 0) << id;
  }
  EXPECT_FALSE(c.FindByIdA(2)->turn_invisible);
  EXPECT_TRUE(c.FindByIdA(2)->rotated);
  EXPECT_NEAR(c.FindByIdA(2)->yaw_rad, Deg(30), 1e-6);
}

TEST(CompareScenes, WithoutAStaticMajorityOnlyTheSupportPlanesAlign) {
  TwoViews s = MakeSetup();
  // Every object of B moves its own way: no two agree.
  for (size_t k = 0; k < s.b.objects.size(); ++k)
    s.b.objects[k].world_from_object.translation += Eigen::Vector3d(0.15 * k, -0.2 * (k % 2), 0);
  const SceneChange c = CompareScenes(s.a, s.b);
  EXPECT_EQ(c.camera.source, "support-plane");
  EXPECT_EQ(c.camera.static_objects, 0);
  EXPECT_LT((c.camera.translation_m - Eigen::Vector3d(0, 0, 0.05)).norm(), 1e-12);  // only the height change
  EXPECT_NEAR(c.camera.pitch_b_rad - c.camera.pitch_a_rad, Deg(6), 1e-9);  // shot angle from the planes
  s.a.support_plane.reset();
  EXPECT_EQ(CompareScenes(s.a, s.b).camera.source, "none");
}

TEST(CompareScenes, JsonCarriesSiAndDisplayUnits) {
  const TwoViews s = MakeSetup();
  const auto j = SceneChangeToJson(CompareScenes(s.a, s.b));
  EXPECT_EQ(j["schema"], "spatialpin-change/1");
  EXPECT_EQ(j["camera"]["source"], "static-objects");
  EXPECT_NEAR(j["camera"]["yaw_deg"].get<double>(), 12, 1e-6);
  const auto& o2 = j["objects"][2];
  EXPECT_EQ(o2["id_a"], 2);
  EXPECT_NEAR(o2["translation_cm"][0].get<double>(), 10, 1e-6);
  EXPECT_EQ(o2["direction"], "counter-clockwise");
  EXPECT_EQ(j["pairs"].size(), 10u);
}

}  // namespace
}  // namespace spatialpin

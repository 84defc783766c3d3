#include "spatialpin/plan/trajectory.h"

#include <opencv2/imgproc.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/image/image_io.h"
#include "spatialpin/mesh/primitives.h"
#include "spatialpin/plan/pick_stack.h"
#include "spatialpin/plan/plan_outputs.h"
#include "spatialpin/plan/plan_test_scene.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

std::vector<SemanticWaypoint> Waypoints(const Scene& scene, const std::string& text) {
  MotionPlan plan = ParseMotionPlanText(text, "p");
  ValidateMotionPlan(plan, scene, 1, "p");
  return PlanWaypoints(plan, scene);
}

// Every sample of the trajectory is free in an independent check: the
// moving cube's 8 corners and centre against the other boxes' exact extents.
bool CornersClear(const Scene& scene, const Trajectory& tr) {
  const SceneObject& m = *scene.Find(1);
  for (const auto& s : tr.samples)
    for (int c = 0; c < 9; ++c) {
      Eigen::Vector3d local = Eigen::Vector3d::Zero();
      if (c < 8) local = Eigen::Vector3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1).cwiseProduct(m.size_m / 2);
      const Eigen::Vector3d p = s.world_from_object * local;
      if (p.z() < -1e-6) return false;
      for (const SceneObject& o : scene.objects) {
        if (o.id == 1) continue;
        const Eigen::Vector3d q = o.world_from_object.Inverse() * p;
        if ((q.cwiseAbs().array() < (o.size_m / 2).array()).all()) return false;
      }
    }
  return true;
}

TEST(Trajectory, OverTheWallEndsAtTheSemanticGoalWithoutCollisions) {
  const Scene scene = testing::TabletopScene();
  // Behind the wall (object 2) at table height, then turned: the path must go over or around it.
  const auto w = Waypoints(scene, "translate_tar_obj(1, 2, [0, 10, -7])\nrotate_self(1, z, 90)\n");
  TrajectoryOptions o;
  o.seed = 4;
  const Trajectory tr = PlanTrajectory(scene, 1, w, o);
  ASSERT_EQ(tr.waypoints.size(), 3u);
  EXPECT_EQ(tr.segments[0].start_offset_m, 0);  // resting on the table is free
  EXPECT_FALSE(tr.segments[0].straight);
  const Rigid3& end = tr.samples.back().world_from_object;
  EXPECT_LT((end.translation - w.back().world_from_object.translation).norm(), 0.01);
  EXPECT_LT(AngleBetween(end.rotation, w.back().world_from_object.rotation), 2 * M_PI / 180);
  EXPECT_TRUE(CornersClear(scene, tr));
  for (size_t i = 1; i < tr.samples.size(); ++i) EXPECT_GT(tr.samples[i].t_s, tr.samples[i - 1].t_s);
  // Same seed, same trajectory.
  const Trajectory again = PlanTrajectory(scene, 1, w, o);
  ASSERT_EQ(again.samples.size(), tr.samples.size());
  for (size_t i = 0; i < tr.samples.size(); ++i)
    EXPECT_TRUE(again.samples[i].world_from_object.translation.isApprox(tr.samples[i].world_from_object.translation));
}

TEST(Trajectory, AGoalInsideTheTargetIsResampledUpward) {
  const Scene scene = testing::TabletopScene();
  // [0, 0, 2] cm is inside cube 3: the rule samples along its +z only.
  const auto w = Waypoints(scene, "translate_tar_obj(1, 3, [0, 0, 2])\n");
  const Trajectory tr = PlanTrajectory(scene, 1, w, TrajectoryOptions());
  const Eigen::Vector3d planned = w.back().world_from_object.translation, got = tr.waypoints.back().resolved.translation;
  EXPECT_GT(tr.segments[0].goal_offset_m, 0.04);  // out of the cube and the mover's half height
  EXPECT_NEAR(got.x(), planned.x(), 1e-9);
  EXPECT_NEAR(got.y(), planned.y(), 1e-9);
  EXPECT_GT(got.z(), planned.z());
  EXPECT_TRUE(CornersClear(scene, tr));
}

TEST(Trajectory, AFreeGoalTheInflatedObstaclesCoverIsReachedExactly) {
  Scene scene = testing::TabletopScene();
  scene.objects.push_back(testing::TestBox(4, {0.02, 0.3, 0.15}, {0.13, 0, 0.075}));  // a wall on the way: no straight move
  // Turned 45°, the 6 cm cube's world box is 8.5 cm wide; set diagonally off cube 3's corner, 5 mm clear of it,
  // that box overlaps the cube while the cube itself does not.
  const auto w = Waypoints(scene, "rotate_self(1, z, 45)\ntranslate_tar_obj(1, 3, [-6.5, -6.5, -1])\n");
  const Trajectory tr = PlanTrajectory(scene, 1, w, TrajectoryOptions());
  ASSERT_EQ(tr.segments.size(), 2u);
  EXPECT_TRUE(tr.segments[0].straight);  // the turn in place
  EXPECT_EQ(tr.segments[1].goal_offset_m, 0);
  EXPECT_GT(tr.segments[1].approach_m, 0);  // the last stretch is checked finely, not by the inflated clusters
  const Rigid3& end = tr.samples.back().world_from_object;
  EXPECT_LT((end.translation - w.back().world_from_object.translation).norm(), 1e-9);
  EXPECT_LT(AngleBetween(end.rotation, w.back().world_from_object.rotation), 1e-9);
  EXPECT_TRUE(CornersClear(scene, tr));
}

TEST(Trajectory, SmallestFreeOffsetPrefersUp) {
  const CollisionWorld world({}, 0.0);
  const auto p = SmallestFreeOffset(world, {0.1, 0.2, -0.0025}, 0.1);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->z(), 0.0005, 1e-9);  // 3 mm straight up: the first free radius
  EXPECT_NEAR(p->x(), 0.1, 1e-12);
  EXPECT_FALSE(SmallestFreeOffset(world, {0, 0, -0.5}, 0.1));
}

TEST(PickStack, PlacesTheCubeOnTheTargetsTop) {
  const Scene scene = testing::TabletopScene();
  const StackPlan plan = PlanStack(scene, 1, 3, StackOptions());
  ASSERT_EQ(plan.object_waypoints.size(), 4u);
  ASSERT_EQ(plan.end_effector.size(), 6u);
  EXPECT_NEAR(plan.placed.translation.z(), 0.08 + 0.03, 1e-6);  // on the 8 cm cube (float mesh vertices)
  const Trajectory tr = PlanTrajectory(scene, 1, plan.object_waypoints, TrajectoryOptions());
  EXPECT_TRUE(CornersClear(scene, tr));
  Rigid3 placed = tr.waypoints.back().resolved;
  placed.translation.z() -= StackOptions().drop_height_m;
  const SceneObject& target = *scene.Find(3);
  const StackCheck c = CheckStack(placed, {0.06, 0.06, 0.06}, target.world_from_object, target.size_m);
  EXPECT_TRUE(c.success);
  EXPECT_NEAR(c.height_gap_m, 0, 1e-6);
  EXPECT_NEAR(c.com_margin_m, 0.04, 1e-6);
  // Off the edge: the centre beyond the top face.
  placed.translation.x() += 0.05;
  EXPECT_FALSE(CheckStack(placed, {0.06, 0.06, 0.06}, target.world_from_object, target.size_m).success);
  EXPECT_THAT(testing::ErrorOf([&] { PlanStack(scene, 1, 1, StackOptions()); }), ::testing::HasSubstr("both object 1"));
}

TEST(PickStack, AReconstructedBallIsMeasuredByItsMeshNotItsTurnedBox) {
  Scene scene = testing::TabletopScene();
  // A 10 cm ball whose reconstructed axes are turned 40° (any turn fits a ball): its box's top is 2 cm higher.
  SceneObject& ball = scene.objects[2];
  ball.size_m = Eigen::Vector3d::Constant(0.1);
  ball.world_from_object = Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX())), {0.3, 0, 0.05});
  ball.mesh_world = MakeSphere(0.05, 3).mesh.Transformed(Sim3(ball.world_from_object));
  const StackPlan plan = PlanStack(scene, 1, 3, StackOptions());
  EXPECT_NEAR(plan.placed.translation.z(), 0.1 + 0.03, 1e-3);  // on the ball's top, not 2 cm above it
  EXPECT_NEAR(plan.placed.translation.x(), 0.3, 2e-3);         // over its cap, not its box's turned top face
  EXPECT_NEAR(plan.placed.translation.y(), 0, 2e-3);
}

TEST(PickStack, ATiltedTargetIsCheckedAlongTheVertical) {
  // A 10 cm cube tilted 30° about x: its top face's centre is 2.5 cm off its centre in y.
  const Rigid3 target(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX())), {0, 0, 0.1});
  const Eigen::Vector3d size = Eigen::Vector3d::Constant(0.1), face = target * Eigen::Vector3d(0, 0, 0.05);
  const Rigid3 over_face(Eigen::Quaterniond::Identity(), face + Eigen::Vector3d(0, 0, 0.2));
  StackCheck c = CheckStack(over_face, {0.04, 0.04, 0.04}, target, size, 1);
  EXPECT_TRUE(c.com_over_top);
  EXPECT_NEAR(c.com_margin_m, 0.05, 1e-9);
  // Far up the target's tilted axis is beyond the face seen from above.
  const Rigid3 up_axis(Eigen::Quaterniond::Identity(), target * Eigen::Vector3d(0, 0, 0.3));
  c = CheckStack(up_axis, {0.04, 0.04, 0.04}, target, size, 1);
  EXPECT_FALSE(c.com_over_top);
}

class TrajectoryFiles : public testing::TempDirTest {
 protected:
  static SceneFolder CameraFolder() {
    SceneFolder folder;
    folder.scene = testing::TabletopScene();
    folder.scene.camera = PinholeCamera::FromVerticalFov(55 * M_PI / 180, 160, 120);
    // Camera 1 m in front (-y), looking along +y: camera z = world y, camera y = world -z.
    Eigen::Matrix3d world_R_camera;
    world_R_camera << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    folder.scene.world_from_camera = Rigid3(world_R_camera, Eigen::Vector3d(0, -1, 0.1));
    return folder;
  }
};

TEST_F(TrajectoryFiles, JsonGlbAndVideoAreWritten) {
  SceneFolder folder = CameraFolder();
  const auto w = Waypoints(folder.scene, "translate_tar_obj(1, 3, [0, 0, 10])\n");
  const Trajectory tr = PlanTrajectory(folder.scene, 1, w, TrajectoryOptions());
  const auto video = WriteTrajectoryOutputs(folder, tr, dir_, true);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "trajectory.json"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "animation.glb"));
  EXPECT_TRUE(std::filesystem::exists(video));
  // The object is drawn where the camera sees it: at the start near the image centre-bottom, at the end to the right.
  const cv::Mat first = RenderTrajectoryFrame(folder.scene, cv::Mat(), tr, 0);
  const cv::Mat last = RenderTrajectoryFrame(folder.scene, cv::Mat(), tr, tr.samples.size() - 1);
  const auto centroid_u = [](const cv::Mat& f) {
    cv::Mat gray;
    cv::extractChannel(f, gray, 2);
    const cv::Moments m = cv::moments(gray > 60, true);
    return m.m00 > 0 ? m.m10 / m.m00 : -1;
  };
  EXPECT_NEAR(centroid_u(first), 80, 8);
  EXPECT_GT(centroid_u(last), 100);
}

TEST_F(TrajectoryFiles, TheObjectsStartPixelsAreInpaintedAway) {
  SceneFolder folder = CameraFolder();
  const Scene& scene = folder.scene;
  // The input image: grey table, the moving cube green where the camera sees it.
  RenderLayers layers;
  layers.ids = true;
  std::vector<RenderItem> items;
  for (const SceneObject& o : scene.objects) items.push_back({&o.mesh_world, Sim3(scene.world_from_camera.Inverse()), o.id});
  const cv::Mat start_px = Render(items, scene.camera, layers).ids == 1;
  ASSERT_GT(cv::countNonZero(start_px), 30);
  cv::Mat rgb(scene.camera.height, scene.camera.width, CV_8UC3, cv::Scalar(120, 120, 120));
  rgb.setTo(cv::Scalar(0, 255, 0), start_px);
  const auto w = Waypoints(scene, "translate_tar_obj(1, 3, [0, 0, 10])\n");
  const Trajectory tr = PlanTrajectory(scene, 1, w, TrajectoryOptions());
  const size_t n = tr.samples.size() - 1;  // the cube is over cube 3 by then, away from its start pixels
  const auto green_share = [&](const cv::Mat& frame) {
    cv::Mat green;
    cv::inRange(frame, cv::Scalar(0, 200, 0), cv::Scalar(80, 255, 80), green);
    return static_cast<double>(cv::countNonZero(green & start_px)) / cv::countNonZero(start_px);
  };
  EXPECT_GT(green_share(RenderTrajectoryFrame(scene, rgb, tr, n)), 0.9);  // drawn over the raw image: seen twice
  // Filled from the silhouette of the mesh, and from the segmenter's mask when the frame has one.
  EXPECT_LT(green_share(RenderTrajectoryFrame(scene, InpaintMovingObject(scene, rgb, 1), tr, n)), 0.02);
  EXPECT_LT(green_share(RenderTrajectoryFrame(scene, InpaintMovingObject(scene, rgb, 1, start_px), tr, n)), 0.02);
  // The frame folder's mask is the one used.
  std::filesystem::create_directories(dir_ / "frame" / "masks");
  WriteMask(dir_ / "frame" / "masks" / "obj_1.png", start_px);
  folder.rgb = rgb;
  folder.frame = dir_ / "frame";
  EXPECT_EQ(cv::countNonZero(FrameObjectMask(folder, 1) != start_px), 0);
  EXPECT_TRUE(FrameObjectMask(folder, 3).empty());
}

}  // namespace
}  // namespace spatialpin

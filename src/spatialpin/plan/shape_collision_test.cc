#include "spatialpin/plan/shape_collision.h"

#include <gtest/gtest.h>

#include <cmath>

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/plan/plan_test_scene.h"

namespace spatialpin {
namespace {

TEST(TriangleBoxOverlap, SeparatingAxes) {
  const Eigen::Vector3d h(0.1, 0.1, 0.1);
  // Through the box, and touching a face (closed sets touch).
  EXPECT_TRUE(TriangleBoxOverlap({-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, h));
  EXPECT_TRUE(TriangleBoxOverlap({0.1, -1, -1}, {0.1, 1, -1}, {0.1, 0, 1}, h));
  // Beside it on a face axis.
  EXPECT_FALSE(TriangleBoxOverlap({0.11, -1, -1}, {0.11, 1, -1}, {0.11, 0, 1}, h));
  // Its bounding box overlaps the box, but its plane x + y + z = 0.35 passes the corner (0.3 away).
  EXPECT_FALSE(TriangleBoxOverlap({0.35, 0, 0}, {0, 0.35, 0}, {0, 0, 0.35}, h));
  EXPECT_TRUE(TriangleBoxOverlap({0.25, 0, 0}, {0, 0.25, 0}, {0, 0, 0.25}, h));
}

TEST(PointTriangleDistance, EachVoronoiRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(PointTriangleDistance({0.2, 0.2, 0.5}, a, b, c), 0.5, 1e-12);         // over the face
  EXPECT_NEAR(PointTriangleDistance({-1, -1, 0}, a, b, c), std::sqrt(2.0), 1e-12);  // vertex a
  EXPECT_NEAR(PointTriangleDistance({2, 0, 0}, a, b, c), 1, 1e-12);                 // vertex b
  EXPECT_NEAR(PointTriangleDistance({0, 3, 0}, a, b, c), 2, 1e-12);                 // vertex c
  EXPECT_NEAR(PointTriangleDistance({0.5, -2, 0}, a, b, c), 2, 1e-12);              // edge ab
  EXPECT_NEAR(PointTriangleDistance({-3, 0.5, 0}, a, b, c), 3, 1e-12);              // edge ac
  EXPECT_NEAR(PointTriangleDistance({1, 1, 0}, a, b, c), std::sqrt(0.5), 1e-12);    // edge bc
}

TEST(ShapeCollision, ABallIsHeldByItsBallWhereItsBoxesMeetACorner) {
  Scene scene = testing::TabletopScene();
  // Object 1 as a 6 cm ball set diagonally off cube 3's vertical edge, 3.3 cm from it: the corners of its
  // boxes (OBB and world box alike, 3 cm half sides) reach into the cube, the ball does not.
  SceneObject& ball = scene.objects[0];
  const double d = 0.033 / std::sqrt(2.0);
  ball.world_from_object = Rigid3(Eigen::Quaterniond::Identity(), {0.26 - d, -0.04 - d, 0.04});
  ball.mesh_world = MakeSphere(0.03, 3).mesh.Transformed(Sim3(ball.world_from_object));
  const ShapeCollision fine(scene, 1);
  EXPECT_TRUE(fine.PoseFree(ball.world_from_object));
  EXPECT_FALSE(
      fine.PoseFree(Rigid3(ball.world_from_object.rotation, ball.Center() + Eigen::Vector3d(0.003, 0.003, 0))));
}

TEST(ShapeCollision, PosesAndMotionsAgainstTheOtherMeshes) {
  const Scene scene = testing::TabletopScene();
  const ShapeCollision fine(scene, 1);
  const Rigid3 start = scene.Find(1)->world_from_object;
  EXPECT_TRUE(fine.PoseFree(start, 0));                                // resting on the table
  EXPECT_FALSE(fine.PoseFree(Rigid3(start.rotation, {0, 0, 0.02})));   // 1 cm into it
  EXPECT_FALSE(fine.PoseFree(Rigid3(start.rotation, {0.3, 0, 0.1})));  // 1 cm into cube 3's top (8 cm + 3 cm)
  EXPECT_TRUE(fine.PoseFree(Rigid3(start.rotation, {0.3, 0, 0.112})));
  // Lifting off the table is free; sliding into cube 3 is not, nor is a turn in place that sweeps into the wall.
  EXPECT_TRUE(fine.MotionFree(start, Rigid3(start.rotation, {0, 0, 0.2})));
  EXPECT_FALSE(fine.MotionFree(start, Rigid3(start.rotation, {0.4, 0, 0.03})));
  const Rigid3 by_wall(start.rotation, {0, 0.2 - 0.02 - 0.031, 0.1});  // 1 mm from the wall's face
  EXPECT_TRUE(fine.PoseFree(by_wall, 0));
  EXPECT_FALSE(fine.MotionFree(
      by_wall, Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ())), by_wall.translation)));
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/plan/shape_collision.h"

#include <gtest/gtest.h>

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

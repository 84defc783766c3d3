#include "spatialpin/mesh/turn_symmetry.h"

#include <gtest/gtest.h>

#include "spatialpin/mesh/primitives.h"

namespace spatialpin {
namespace {

const Eigen::Vector3d kCenter = Eigen::Vector3d::Zero(), kUp(0, 0, 1);

TEST(TurnSymmetry, ASphereOrAnUprightCylinderOrConeHidesItsTurn) {
  EXPECT_TRUE(TurnInvisibleAbout(MakeSphere(0.05).mesh, kCenter, kUp));
  EXPECT_TRUE(TurnInvisibleAbout(MakeSphere(0.05).mesh, kCenter, Eigen::Vector3d(1, 1, 0)));
  EXPECT_TRUE(TurnInvisibleAbout(MakeCylinder(0.04, 0.1).mesh, kCenter, kUp));
  EXPECT_TRUE(TurnInvisibleAbout(MakeCone(0.04, 0.1).mesh, kCenter, kUp));
}

TEST(TurnSymmetry, ABoxAMugALyingCylinderOrACoarseMeshShowIt) {
  EXPECT_FALSE(TurnInvisibleAbout(MakeBox(0.1, 0.1, 0.1).mesh, kCenter, kUp));
  EXPECT_FALSE(TurnInvisibleAbout(MakeMug(0.04, 0.1).mesh, kCenter, kUp));  // the handle
  EXPECT_FALSE(TurnInvisibleAbout(MakeCylinder(0.04, 0.1).mesh, kCenter, Eigen::Vector3d(1, 0, 0)));
  EXPECT_FALSE(TurnInvisibleAbout(MakeCylinder(0.04, 0.1, 8).mesh, kCenter, kUp));  // an octagonal prism
  // Off its axis, a cylinder swings round: visible.
  EXPECT_FALSE(TurnInvisibleAbout(MakeCylinder(0.04, 0.1).mesh, Eigen::Vector3d(0.03, 0, 0), kUp));
  EXPECT_FALSE(TurnInvisibleAbout(TriangleMesh{}, kCenter, kUp));
}

}  // namespace
}  // namespace spatialpin

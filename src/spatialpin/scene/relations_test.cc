#include "spatialpin/scene/relations.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace spatialpin {
namespace {

Eigen::Vector3d Polar(double deg, double z = 0) {
  const double r = deg * M_PI / 180;
  return {std::cos(r), std::sin(r), z};
}

TEST(ClassifyDirection, SectorCentresAndVertical) {
  EXPECT_EQ(ClassifyDirection({1, 0, 0}), Direction::kRight);
  EXPECT_EQ(ClassifyDirection({-1, 0, 0}), Direction::kLeft);
  EXPECT_EQ(ClassifyDirection({0, 1, 0}), Direction::kBack);
  EXPECT_EQ(ClassifyDirection({0, -1, 0}), Direction::kFront);  // toward the viewer
  EXPECT_EQ(ClassifyDirection({1, 1, 0}), Direction::kBackRight);
  EXPECT_EQ(ClassifyDirection({-1, 1, 0}), Direction::kBackLeft);
  EXPECT_EQ(ClassifyDirection({-1, -1, 0}), Direction::kFrontLeft);
  EXPECT_EQ(ClassifyDirection({1, -1, 0}), Direction::kFrontRight);
  EXPECT_EQ(ClassifyDirection({0.1, 0.2, 2}), Direction::kAbove);
  EXPECT_EQ(ClassifyDirection({0.1, 0.2, -2}), Direction::kBelow);
  EXPECT_FALSE(ClassifyDirection({0, 0, 0}).has_value());
}

TEST(ClassifyDirection, Boundaries) {
  // Sector edges at +-22.5 degrees around each direction.
  EXPECT_EQ(ClassifyDirection(Polar(22.4)), Direction::kRight);
  EXPECT_EQ(ClassifyDirection(Polar(22.6)), Direction::kBackRight);
  EXPECT_EQ(ClassifyDirection(Polar(-22.4)), Direction::kRight);
  EXPECT_EQ(ClassifyDirection(Polar(-22.6)), Direction::kFrontRight);
  EXPECT_EQ(ClassifyDirection(Polar(157.6)), Direction::kLeft);
  EXPECT_EQ(ClassifyDirection(Polar(-157.6)), Direction::kLeft);
  EXPECT_EQ(ClassifyDirection(Polar(-112.4)), Direction::kFront);
  EXPECT_EQ(ClassifyDirection({-1, -1e-15, 0}), Direction::kLeft);  // just below -180 wraps to left
  // Vertical only when the vertical offset strictly dominates.
  EXPECT_EQ(ClassifyDirection({0.6, 0.8, 1.0}), Direction::kBackRight);
  EXPECT_EQ(ClassifyDirection({0.6, 0.8, 1.001}), Direction::kAbove);
  EXPECT_EQ(ClassifyDirection({0, -1, -1.001}), Direction::kBelow);
}

TEST(ClassifyDirection, LabelsText) {
  EXPECT_EQ(ToString(Direction::kFrontLeft), "front-left");
  EXPECT_EQ(ToString(Direction::kBelow), "below");
  EXPECT_EQ(ToString(Direction::kBackRight), "back-right");
}

Rigid3 At(const Eigen::Vector3d& t, double yaw_rad = 0, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  return Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, axis.normalized())), t);
}

TEST(BoxSurfaceGap, AxisAlignedFaceEdgeAndOverlap) {
  const Eigen::Vector3d one(1, 1, 1);
  EXPECT_NEAR(BoxSurfaceGap(At({0, 0, 0}), one, At({3, 0, 0}), one), 2.0, 1e-6);
  // Offset diagonally: the closest features are two edges.
  EXPECT_NEAR(BoxSurfaceGap(At({0, 0, 0}), one, At({3, 3, 0}), one), std::sqrt(8.0), 1e-6);
  // Corner to corner.
  EXPECT_NEAR(BoxSurfaceGap(At({0, 0, 0}), one, At({2, 2, 2}), one), std::sqrt(3.0), 1e-6);
  EXPECT_EQ(BoxSurfaceGap(At({0, 0, 0}), one, At({1, 0, 0}), one), 0.0);     // touching
  EXPECT_EQ(BoxSurfaceGap(At({0, 0, 0}), one, At({0.5, 0.2, 0}), one), 0.0);  // overlapping
  // Elongated box reaching into the other's space.
  EXPECT_EQ(BoxSurfaceGap(At({0, 0, 0}), one, At({2, 0, 0}), Eigen::Vector3d(3, 0.1, 0.1)), 0.0);
}

TEST(BoxSurfaceGap, RotatedCornerFacingAFace) {
  const Eigen::Vector3d one(1, 1, 1);
  // b turned 45 degrees about z points an edge at a's +x face.
  EXPECT_NEAR(BoxSurfaceGap(At({0, 0, 0}), one, At({3, 0, 0}, M_PI / 4), one), 3 - 0.5 - std::sqrt(0.5), 1e-6);
  // Offset diagonally, b turned 45 degrees shows a face to a's vertical edge
  // (the general case is checked against sampling below).
  const double gap = BoxSurfaceGap(At({0, 0, 0}), one, At({1.2, 1.2, 0}, M_PI / 4), one);
  EXPECT_NEAR(gap, std::sqrt(1.2 * 1.2 * 2) - std::sqrt(0.5) - 0.5, 1e-6);
}

// Independent check: the minimum distance from a dense grid of points on b's
// surface to box a (point-to-box distance is exact by clamping).
double SampledGap(const Rigid3& wa, const Eigen::Vector3d& sa, const Rigid3& wb, const Eigen::Vector3d& sb, int n) {
  const Rigid3 a_from_world = wa.Inverse();
  double best = 1e9;
  for (int face = 0; face < 6; ++face) {
    const int k = face / 2;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        Eigen::Vector3d local;
        local[k] = (face % 2 ? 0.5 : -0.5) * sb[k];
        local[(k + 1) % 3] = (i / double(n) - 0.5) * sb[(k + 1) % 3];
        local[(k + 2) % 3] = (j / double(n) - 0.5) * sb[(k + 2) % 3];
        const Eigen::Vector3d p = a_from_world * (wb * local);
        const Eigen::Vector3d outside = (p.cwiseAbs() - 0.5 * sa).cwiseMax(0.0);
        best = std::min(best, outside.norm());
      }
  }
  return best;
}

TEST(BoxSurfaceGap, MatchesDenseSamplingForRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int separated = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d sa(0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)));
    const Eigen::Vector3d sb(0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)));
    const Rigid3 wa = At({u(rng), u(rng), u(rng)}, 3 * u(rng), {u(rng), u(rng), u(rng)});
    const Rigid3 wb = At({2 * u(rng), 2 * u(rng), 2 * u(rng)}, 3 * u(rng), {u(rng), u(rng), u(rng)});
    const double gap = BoxSurfaceGap(wa, sa, wb, sb);
    const double sampled = SampledGap(wa, sa, wb, sb, 120);
    const double spacing = sb.maxCoeff() / 120;
    if (gap == 0) {
      // Overlap: some sampled surface point of b is inside a, or a lies inside b.
      EXPECT_LT(sampled, spacing) << "trial " << trial;
      continue;
    }
    ++separated;
    EXPECT_LE(gap, sampled + 1e-6) << "trial " << trial;
    EXPECT_GE(gap, sampled - spacing) << "trial " << trial;
  }
  EXPECT_GE(separated, 5);
}

SceneObject Obj(int id, const Eigen::Vector3d& c, bool ok = true) {
  SceneObject o;
  o.id = id;
  o.name = "obj" + std::to_string(id);
  o.ok = ok;
  o.world_from_object = At(c);
  o.size_m = {0.1, 0.1, 0.1};
  return o;
}

TEST(ClosestPerDirection, PicksTheNearestPerLabelAndSkipsFailed) {
  Scene s;
  s.objects = {Obj(0, {0, 0, 0}),        Obj(1, {0.5, 0, 0}),   Obj(2, {0.3, 0.05, 0}),
               Obj(3, {-0.4, -0.4, 0}), Obj(4, {0, 0, 0.6}),  Obj(5, {0.1, 0, 0}, false)};
  const std::vector<ObjectRelations> rel = ClosestPerDirection(s);
  ASSERT_EQ(rel.size(), 5u);  // failed object 5 is not a subject
  const ObjectRelations& r0 = rel[0];
  EXPECT_EQ(r0.id, 0);
  ASSERT_TRUE(r0[Direction::kRight].has_value());
  EXPECT_EQ(r0[Direction::kRight]->id, 2);  // 0.30 m beats 0.50 m; failed 5 at 0.1 m is ignored
  EXPECT_NEAR(r0[Direction::kRight]->center_distance_m, std::hypot(0.3, 0.05), 1e-12);
  EXPECT_NEAR(r0[Direction::kRight]->surface_gap_m, 0.2, 1e-6);
  ASSERT_TRUE(r0[Direction::kFrontLeft].has_value());
  EXPECT_EQ(r0[Direction::kFrontLeft]->id, 3);
  EXPECT_NEAR(r0[Direction::kFrontLeft]->surface_gap_m, std::sqrt(2 * 0.3 * 0.3), 1e-6);
  ASSERT_TRUE(r0[Direction::kAbove].has_value());
  EXPECT_EQ(r0[Direction::kAbove]->id, 4);
  EXPECT_NEAR(r0[Direction::kAbove]->surface_gap_m, 0.5, 1e-6);
  EXPECT_FALSE(r0[Direction::kLeft].has_value());
  EXPECT_FALSE(r0[Direction::kBelow].has_value());
  // From object 4 (0.6 m up) every other offset is steeper than 45 degrees, so
  // all are below it; object 0 straight under it is the closest.
  const ObjectRelations& r4 = rel[4];
  ASSERT_TRUE(r4[Direction::kBelow].has_value());
  EXPECT_EQ(r4[Direction::kBelow]->id, 0);
}

TEST(ClosestPerDirection, TiesGoToTheLowerId) {
  Scene s;
  s.objects = {Obj(0, {0, 0, 0}), Obj(7, {1, 0, 0.1}), Obj(3, {1, 0, -0.1})};
  const auto rel = ClosestPerDirection(s);
  ASSERT_TRUE(rel[0][Direction::kRight].has_value());
  EXPECT_EQ(rel[0][Direction::kRight]->id, 3);
}

}  // namespace
}  // namespace spatialpin

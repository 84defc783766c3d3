#include "spatialpin/geometry/obb.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

Eigen::Matrix3d Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

// Points uniform by area on the surface of the box world_from_box · [-e/2, e/2].
std::vector<Eigen::Vector3d> BoxSurface(const Eigen::Vector3d& extents, const Rigid3& world_from_box, int count,
                                        std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  const Eigen::Vector3d face_area(extents[1] * extents[2], extents[0] * extents[2], extents[0] * extents[1]);
  std::discrete_distribution<int> face({face_area[0], face_area[1], face_area[2]});
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p(unit(rng) * extents[0], unit(rng) * extents[1], unit(rng) * extents[2]);
    const int f = face(rng);
    p[f] = (unit(rng) < 0 ? -0.5 : 0.5) * extents[f];
    points.push_back(world_from_box * p);
  }
  return points;
}

TEST(OrientedBox, CornersVolumeContainsAndTransforms) {
  const OrientedBox box{{1, 2, 3}, Rot(0.4, {0, 0, 1}), {0.4, 0.2, 0.1}};
  EXPECT_NEAR(box.Volume(), 0.008, 1e-15);
  const auto corners = box.Corners();
  // Corner 0 is the (-,-,-) corner and corner 7 the (+,+,+) one.
  EXPECT_TRUE(corners[0].isApprox(box.center - box.axes * Eigen::Vector3d(0.2, 0.1, 0.05)));
  EXPECT_TRUE(corners[7].isApprox(box.center + box.axes * Eigen::Vector3d(0.2, 0.1, 0.05)));
  EXPECT_TRUE(corners[1].isApprox(box.center + box.axes * Eigen::Vector3d(0.2, -0.1, -0.05)));
  for (const auto& c : corners) EXPECT_TRUE(box.Contains(c));
  EXPECT_TRUE(box.Contains(box.center + box.axes.col(0) * 0.19));
  EXPECT_FALSE(box.Contains(box.center + box.axes.col(0) * 0.21));
  EXPECT_FALSE(box.Contains(box.center + Eigen::Vector3d(0, 0, 0.06)));
  EXPECT_TRUE(box.Contains(box.center + Eigen::Vector3d(0, 0, 0.06), 0.011));

  const Rigid3 b_from_a(Eigen::Quaterniond(Rot(1.0, {1, 1, 0})), Eigen::Vector3d(-1, 0, 2));
  const OrientedBox moved = box.Transformed(b_from_a);
  const auto moved_corners = moved.Corners();
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(moved_corners[k].isApprox(b_from_a * corners[k], 1e-12));
  const Sim3 scaled(2.0, b_from_a.rotation, b_from_a.translation);
  const OrientedBox grown = box.Transformed(scaled);
  EXPECT_TRUE(grown.extents.isApprox(2 * box.extents));
  EXPECT_TRUE(grown.Corners()[5].isApprox(scaled * corners[5], 1e-12));
}

TEST(OrientedBox, FitWithAxesIsTight) {
  const Eigen::Matrix3d axes = Rot(0.3, {1, 0, 0});
  const std::vector<Eigen::Vector3d> local = {{0, 0, 0}, {1, 2, 3}, {-1, 0.5, 0}, {0.2, -1, 1}};
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : local) points.push_back(axes * p);
  const OrientedBox box = FitBoxWithAxes(points, axes);
  EXPECT_TRUE(box.extents.isApprox(Eigen::Vector3d(2, 3, 3)));
  EXPECT_TRUE(box.ToLocal(points[1]).isApprox(Eigen::Vector3d(1, 1.5, 1.5)));
  EXPECT_THROW(FitBoxWithAxes(points, 2 * axes), Error);
  EXPECT_THROW(FitBoxWithAxes({}, axes), Error);
}

TEST(AssignObjectAxes, SmallYawKeepsAxesInPlace) {
  const OrientedBox box{{0, 1, 0}, Rot(M_PI / 6, {0, 0, 1}), {0.5, 0.3, 0.2}};
  const ObjectAxes axes = AssignObjectAxes(box);
  EXPECT_EQ(axes.box_column, (std::array<int, 3>{0, 1, 2}));
  EXPECT_NEAR(AngleDeg(axes.rotation.col(0), Eigen::Vector3d::UnitX()), 30.0, 1e-9);
  EXPECT_TRUE(axes.rotation.isApprox(box.axes));
  EXPECT_TRUE(axes.size.isApprox(box.extents));
  EXPECT_TRUE(axes.center.isApprox(box.center));
}

TEST(AssignObjectAxes, UndoesAPermutationAndFollowsExtents) {
  Eigen::Matrix3d permuted;
  permuted.col(0) = Eigen::Vector3d::UnitZ();
  permuted.col(1) = Eigen::Vector3d::UnitX();
  permuted.col(2) = Eigen::Vector3d::UnitY();
  const ObjectAxes axes = AssignObjectAxes({{0, 0, 0}, permuted, {3, 1, 2}});
  EXPECT_TRUE(axes.rotation.isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_EQ(axes.box_column, (std::array<int, 3>{1, 2, 0}));
  EXPECT_TRUE(axes.size.isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(AssignObjectAxes, SignsEachAxisTowardItsWorldAxis) {
  // Turned half a turn about z and tilted a little: x and y both point backward.
  const Eigen::Matrix3d r = Rot(0.1, {1, 0, 0}) * Rot(M_PI, {0, 0, 1});
  const ObjectAxes axes = AssignObjectAxes({{0, 0, 0}, r, {0.4, 0.3, 0.2}});
  EXPECT_TRUE(axes.rotation.isApprox(Rot(0.1, {1, 0, 0}), 1e-12));
  EXPECT_TRUE(axes.size.isApprox(Eigen::Vector3d(0.4, 0.3, 0.2)));
}

TEST(AssignObjectAxes, LeftHandedBoxComesOutRightHanded) {
  // A mirrored box frame (z flipped), as a reflected fit could produce.
  const Eigen::Matrix3d mirrored = Rot(0.2, {1, 0, 0}) * Eigen::Vector3d(1, 1, -1).asDiagonal();
  ASSERT_LT(mirrored.determinant(), 0);
  const ObjectAxes axes = AssignObjectAxes({{0, 0, 0}, mirrored, {0.4, 0.3, 0.2}});
  EXPECT_NEAR(axes.rotation.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(axes.rotation.isApprox(Rot(0.2, {1, 0, 0}), 1e-12));
}

TEST(AssignObjectAxes, TieGoesToIdentity) {
  const ObjectAxes axes = AssignObjectAxes({{0, 0, 0}, Rot(M_PI / 4, {0, 0, 1}), {0.4, 0.3, 0.2}});
  EXPECT_EQ(axes.box_column, (std::array<int, 3>{0, 1, 2}));
  EXPECT_TRUE(axes.size.isApprox(Eigen::Vector3d(0.4, 0.3, 0.2)));
}

// Over random frames of both handednesses: the result is a rotation whose axes
// are the box's (up to sign), whose extents follow them, whose permutation
// scores at least as well as every other one, and whose every axis has a
// non-negative dot with its world axis — so the weakest-axis flip of the rule
// never had to fire (obb.cc proves why).
TEST(AssignObjectAxes, RandomFramesObeyTheRule) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal(0, 1);
  std::array<int, 3> permutation;
  for (int trial = 0; trial < 5000; ++trial) {
    Eigen::Matrix3d r = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
    if (trial % 2) r.col(trial % 3) *= -1;
    const Eigen::Vector3d extents(1, 2, 3);
    const ObjectAxes axes = AssignObjectAxes({{0, 0, 0}, r, extents});
    ASSERT_NEAR(axes.rotation.determinant(), 1.0, 1e-9);
    double chosen = 0;
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(axes.rotation(i, i), 0.0);
      chosen += axes.rotation(i, i);
      ASSERT_NEAR(std::abs(axes.rotation.col(i).dot(r.col(axes.box_column[i]))), 1.0, 1e-12);
      ASSERT_EQ(axes.size[i], extents[axes.box_column[i]]);
    }
    permutation = {0, 1, 2};
    do {
      double score = 0;
      for (int i = 0; i < 3; ++i) score += std::abs(r(i, permutation[i]));
      ASSERT_LE(score, chosen + 1e-12);
    } while (std::next_permutation(permutation.begin(), permutation.end()));
  }
}

TEST(AssignObjectAxes, BoxInCameraFrameGetsWorldAxes) {
  // A box upright in front of a horizontal camera: its height runs along
  // camera -y (image up), which is world z.
  const OrientedBox in_camera{{0, 0, 2}, Eigen::Matrix3d::Identity(), {0.3, 0.5, 0.2}};
  const Rigid3 world_from_camera = WorldFromCameraForShotAngle(ShotAngle::kHorizontal);
  const ObjectAxes axes = AssignObjectAxes(in_camera, world_from_camera);
  EXPECT_TRUE(axes.rotation.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_TRUE(axes.size.isApprox(Eigen::Vector3d(0.3, 0.2, 0.5)));
  EXPECT_TRUE(axes.center.isApprox(Eigen::Vector3d(0, 2, 0)));
  EXPECT_TRUE(axes.WorldFromObject().RotationMatrix().isApprox(axes.rotation, 1e-12));
  EXPECT_TRUE(axes.Box().Contains(world_from_camera * Eigen::Vector3d(0.14, -0.24, 2.09)));
}

TEST(AssignObjectAxes, RejectsNonOrthonormalAxes) {
  Eigen::Matrix3d skew = Eigen::Matrix3d::Identity();
  skew(0, 1) = 0.1;
  EXPECT_THROW(AssignObjectAxes({{0, 0, 0}, skew, {1, 1, 1}}), Error);
  EXPECT_THROW(AssignObjectAxes({{NAN, 0, 0}, Eigen::Matrix3d::Identity(), {1, 1, 1}}), Error);
}

TEST(TiltFromVertical, AngleOfLocalZFromUp) {
  EXPECT_NEAR(TiltFromVertical(Eigen::Matrix3d::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(TiltFromVertical(Rot(0.3, {1, 0, 0})), 0.3, 1e-12);
  EXPECT_NEAR(TiltFromVertical(Rot(1.2, {0, 0, 1}) * Rot(0.7, {0, 1, 0})), 0.7, 1e-12);
  EXPECT_NEAR(TiltFromVertical(Rot(M_PI, {1, 0, 0})), M_PI, 1e-12);
}

TEST(MinimalObb, RecoversARotatedBox) {
  const Eigen::Vector3d extents(0.4, 0.25, 0.1);
  const Rigid3 world_from_box(Eigen::Quaterniond(Rot(0.7, {1, 2, 3})), Eigen::Vector3d(0.2, 1.5, -0.3));
  const auto points = BoxSurface(extents, world_from_box, 10000, 1);
  const OrientedBox box = MinimalObb(points);
  const Eigen::Matrix3d truth = world_from_box.RotationMatrix();
  EXPECT_NEAR(box.axes.determinant(), 1.0, 1e-9);
  for (int i = 0; i < 3; ++i) {
    // The box axes come in any order and sign: match each true axis.
    Eigen::Index j = 0;
    (box.axes.transpose() * truth.col(i)).cwiseAbs().maxCoeff(&j);
    EXPECT_LT(AngleDeg(box.axes.col(j), truth.col(i) * (box.axes.col(j).dot(truth.col(i)) < 0 ? -1 : 1)), 1.0);
    EXPECT_NEAR(box.extents[j], extents[i], 0.01 * extents[i]);
  }
  EXPECT_TRUE(box.center.isApprox(world_from_box.translation, 1e-3));
  for (const auto& p : points) ASSERT_TRUE(box.Contains(p, 1e-9));
}

TEST(MinimalObb, BeatsPcaOnAnLShape) {
  // An L in the xy plane (two 1 x 0.2 bars), 0.1 thick: its principal axes run
  // along the diagonal, where the box is 1.2x larger than the axis-aligned one.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 4000; ++i) {
    const double along = unit(rng), across = 0.2 * unit(rng), z = 0.1 * unit(rng);
    points.push_back(i % 2 ? Eigen::Vector3d(along, across, z) : Eigen::Vector3d(across, along, z));
  }
  for (double x : {0.0, 1.0}) {
    for (double z : {0.0, 0.1}) {
      points.emplace_back(x, 0, z);
      points.emplace_back(0, x, z);
    }
  }
  const OrientedBox minimal = MinimalObb(points);
  const OrientedBox pca = PcaObb(points);
  EXPECT_NEAR(pca.Volume(), 0.12, 0.005);
  EXPECT_NEAR(minimal.Volume(), 0.1, 0.001);
  EXPECT_LT(minimal.Volume(), 0.9 * pca.Volume());
}

TEST(MinimalObb, SameInputSameOutput) {
  const auto points = BoxSurface({0.3, 0.2, 0.15}, Rigid3(Eigen::Quaterniond(Rot(0.4, {0, 1, 1})), {0, 0, 1}), 2000, 4);
  const OrientedBox a = MinimalObb(points, 7);
  const OrientedBox b = MinimalObb(points, 7);
  EXPECT_EQ(a.axes, b.axes);
  EXPECT_EQ(a.extents, b.extents);
  EXPECT_EQ(a.center, b.center);
}

TEST(MinimalObb, DegenerateSets) {
  // Coplanar: the minimum-area rectangle in the plane, with zero thickness.
  const Eigen::Matrix3d r = Rot(0.5, {1, -1, 2});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  std::vector<Eigen::Vector3d> planar;
  for (int i = 0; i < 500; ++i) planar.push_back(r * Eigen::Vector3d(2 * unit(rng), unit(rng), 0));
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-0.5, 0.5}) planar.push_back(r * Eigen::Vector3d(sx, sy, 0));
  }
  OrientedBox box = MinimalObb(planar);
  Eigen::Vector3d sorted = box.extents;
  std::sort(sorted.data(), sorted.data() + 3);
  EXPECT_TRUE(sorted.isApprox(Eigen::Vector3d(0, 1, 2), 1e-9)) << sorted.transpose();
  EXPECT_NEAR(box.axes.determinant(), 1.0, 1e-9);

  // Collinear: the segment.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 10; ++i) line.push_back(Eigen::Vector3d(1, 2, 2) * (0.1 * i));
  box = MinimalObb(line);
  sorted = box.extents;
  std::sort(sorted.data(), sorted.data() + 3);
  EXPECT_TRUE(sorted.isApprox(Eigen::Vector3d(0, 0, 3), 1e-9)) << sorted.transpose();

  // Three points: the PCA box still holds them.
  const std::vector<Eigen::Vector3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  box = MinimalObb(three);
  for (const auto& p : three) EXPECT_TRUE(box.Contains(p));
  EXPECT_NEAR(box.extents.minCoeff(), 0.0, 1e-12);

  EXPECT_THROW(MinimalObb({}), Error);
  EXPECT_THROW(MinimalObb({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, INFINITY}}), Error);
  EXPECT_THROW(PcaObb({}), Error);
}

TEST(PcaObb, LargestVarianceFirstAndRightHanded) {
  const Rigid3 world_from_box(Eigen::Quaterniond(Rot(0.9, {3, 1, -1})), Eigen::Vector3d(1, 1, 1));
  const OrientedBox box = PcaObb(BoxSurface({0.1, 0.6, 0.3}, world_from_box, 20000, 6));
  EXPECT_NEAR(box.axes.determinant(), 1.0, 1e-9);
  const Eigen::Matrix3d truth = world_from_box.RotationMatrix();
  for (int i = 0; i < 2; ++i) {  // sign convention: largest component positive
    Eigen::Index largest = 0;
    box.axes.col(i).cwiseAbs().maxCoeff(&largest);
    EXPECT_GT(box.axes(largest, i), 0.0);
  }
  EXPECT_GT(std::abs(box.axes.col(0).dot(truth.col(1))), std::cos(2.0 * M_PI / 180));
  EXPECT_GT(std::abs(box.axes.col(1).dot(truth.col(2))), std::cos(2.0 * M_PI / 180));
  EXPECT_NEAR(box.extents[0], 0.6, 0.01);
}

}  // namespace
}  // namespace spatialpin

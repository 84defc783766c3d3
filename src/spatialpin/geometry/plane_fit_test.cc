#include "spatialpin/geometry/plane_fit.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Points on the plane through `origin` with unit normal `normal`, Gaussian
// noise of sigma_m along the normal, and a fraction of outliers uniform in a
// cube around it.
std::vector<Eigen::Vector3d> NoisyPlane(const Eigen::Vector3d& normal, const Eigen::Vector3d& origin, int count,
                                        double sigma_m, double outlier_fraction, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma_m);
  const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Eigen::Vector3d> points;
  const int outliers = static_cast<int>(outlier_fraction * count);
  for (int i = 0; i < count - outliers; ++i) points.push_back(origin + u * unit(rng) + v * unit(rng) + normal * noise(rng));
  for (int i = 0; i < outliers; ++i) points.push_back(origin + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
  std::shuffle(points.begin(), points.end(), rng);
  return points;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(PlaneFit, RecoversNoisyPlaneDespiteFortyPercentOutliers) {
  const Eigen::Vector3d normal = Eigen::Vector3d(0.2, -0.9, 0.4).normalized();
  const Eigen::Vector3d origin(0.3, 1.2, -0.5);
  const auto points = NoisyPlane(normal, origin, 2000, 0.002, 0.4, 7);
  PlaneFitOptions options;
  options.threshold_m = 0.006;
  options.seed = 11;
  const PlaneFit fit = FitPlaneRansac(points, options);
  EXPECT_LT(std::min(AngleDeg(fit.plane.normal, normal), AngleDeg(fit.plane.normal, -normal)), 0.5);
  EXPECT_NEAR(fit.plane.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(fit.plane.SignedDistance(origin)), 0.0, 1e-3);
  // 1200 plane points, nearly all within 3 sigma, plus the few outliers that
  // happen to fall in the 12 mm band (about 0.6% of 800).
  EXPECT_GT(fit.inliers.size(), 1180u);
  EXPECT_LT(fit.inliers.size(), 1230u);
  EXPECT_TRUE(std::is_sorted(fit.inliers.begin(), fit.inliers.end()));
  EXPECT_NEAR(fit.rms_m, 0.002, 0.0005);
}

TEST(PlaneFit, SameSeedSameOutput) {
  const auto points = NoisyPlane(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), 500, 0.01, 0.5, 3);
  PlaneFitOptions options;
  options.threshold_m = 0.02;
  options.seed = 42;
  const PlaneFit a = FitPlaneRansac(points, options);
  const PlaneFit b = FitPlaneRansac(points, options);
  EXPECT_EQ(a.plane.normal, b.plane.normal);
  EXPECT_EQ(a.plane.offset, b.plane.offset);
  EXPECT_EQ(a.inliers, b.inliers);
}

TEST(PlaneFit, OrientsNormalTowardGivenPoint) {
  // A table 0.8 m below a camera at the origin (OpenCV frame: y down), seen
  // from either side: the normal must face the camera, i.e. point along -y.
  const auto points = NoisyPlane(Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 0.8, 2.0), 300, 0.001, 0.0, 5);
  PlaneFitOptions options;
  options.orient_toward = Eigen::Vector3d::Zero();
  const PlaneFit fit = FitPlaneRansac(points, options);
  EXPECT_LT(AngleDeg(fit.plane.normal, -Eigen::Vector3d::UnitY()), 0.5);
  EXPECT_GT(fit.plane.SignedDistance(Eigen::Vector3d::Zero()), 0.79);
  options.orient_toward = Eigen::Vector3d(0, 5, 2);  // now from below
  EXPECT_LT(AngleDeg(FitPlaneRansac(points, options).plane.normal, Eigen::Vector3d::UnitY()), 0.5);
}

TEST(PlaneFit, LeastSquaresIsExactOnPlanarPoints) {
  const Eigen::Vector3d normal = Eigen::Vector3d(1, 2, 3).normalized();
  const auto points = NoisyPlane(normal, Eigen::Vector3d(1, 0, 0), 50, 0.0, 0.0, 1);
  const Plane plane = FitPlaneLeastSquares(points);
  EXPECT_NEAR(std::abs(plane.normal.dot(normal)), 1.0, 1e-12);
  for (const auto& p : points) EXPECT_NEAR(plane.SignedDistance(p), 0.0, 1e-12);
  EXPECT_TRUE(plane.Project(Eigen::Vector3d(3, 3, 3)).isApprox(
      Eigen::Vector3d(3, 3, 3) - plane.SignedDistance(Eigen::Vector3d(3, 3, 3)) * plane.normal));
  EXPECT_NEAR(plane.SignedDistance(plane.Project(Eigen::Vector3d(3, 3, 3))), 0.0, 1e-12);
}

// A camera 1.2 m above the floor (camera y points down) faces a wall 3.5 m
// away that holds most points, and the wall's depth noise (3 cm, a Kinect's
// at that range) is thicker than the 1 cm inlier band: RANSAC alone returns
// slab after slab of the wall (SUN RGB-D frame 2 did five times).
TEST(PlaneFit, SupportPlaneIsTheFloorNotTheLargerWallBehindIt) {
  std::vector<Eigen::Vector3d> points = NoisyPlane(Eigen::Vector3d::UnitZ(), {0, 0, 3.5}, 20000, 0.03, 0.0, 5);
  const std::size_t first_floor = points.size();
  for (const Eigen::Vector3d& p : NoisyPlane(Eigen::Vector3d::UnitY(), {0, 1.2, 2.0}, 1500, 0.003, 0.0, 6))
    points.push_back(p);
  PlaneFitOptions options;
  options.threshold_m = 0.01;
  options.seed = 3;
  ASSERT_GT(std::abs(FitPlaneRansac(points, options).plane.normal.z()), 0.99);  // the wall is the largest
  const PlaneFit fit = FitSupportPlaneRansac(points, options);
  EXPECT_LT(AngleDeg(fit.plane.normal, -Eigen::Vector3d::UnitY()), 1.0);  // up, toward the camera
  EXPECT_NEAR(fit.plane.offset, 1.2, 0.01);
  EXPECT_GT(fit.inliers.size(), 1400u);
  for (std::size_t i : fit.inliers) ASSERT_GE(i, first_floor) << "the inliers index the input";
}

// Seen straight from above, a table faces the camera, not up in the image:
// the largest plane is the support.
TEST(PlaneFit, SupportPlaneSeenFromAboveIsTheLargest) {
  std::vector<Eigen::Vector3d> points = NoisyPlane(Eigen::Vector3d::UnitZ(), {0, 0, 1.0}, 3000, 0.002, 0.2, 8);
  PlaneFitOptions options;
  options.threshold_m = 0.006;
  const PlaneFit fit = FitSupportPlaneRansac(points, options);
  EXPECT_LT(AngleDeg(fit.plane.normal, -Eigen::Vector3d::UnitZ()), 0.5);
  EXPECT_NEAR(fit.plane.offset, 1.0, 0.005);
  EXPECT_THROW(FitSupportPlaneRansac({{0, 0, 1}, {1, 0, 1}}, options), Error);
}

TEST(PlaneFit, BadInputIsAClearError) {
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(FitPlaneRansac(two), Error);
  EXPECT_THROW(FitPlaneLeastSquares(two), Error);
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_THROW(FitPlaneLeastSquares(line), Error);
  EXPECT_THROW(FitPlaneRansac(line), Error);
  std::vector<Eigen::Vector3d> with_nan = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}};
  EXPECT_THROW(FitPlaneRansac(with_nan), Error);
  // Half the points on a plane: asking for 80% support must fail, naming the counts.
  const auto points = NoisyPlane(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), 400, 0.001, 0.5, 9);
  PlaneFitOptions options;
  options.min_inlier_fraction = 0.8;
  try {
    FitPlaneRansac(points, options);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 320 of the 400 points"), std::string::npos) << e.what();
  }
  options.min_inlier_fraction = 0.4;
  EXPECT_NO_THROW(FitPlaneRansac(points, options));
  options.threshold_m = 0;
  EXPECT_THROW(FitPlaneRansac(points, options), Error);
}

}  // namespace
}  // namespace spatialpin

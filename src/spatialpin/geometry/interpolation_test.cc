#include "spatialpin/geometry/interpolation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

const std::vector<Eigen::Vector3d> kWiggle = {{0, 0, 0}, {0.3, 0.1, 0.05}, {0.5, 0.4, 0.1}, {0.4, 0.7, 0.3}, {0.8, 0.9, 0.2}};

TEST(CubicSpline3, PassesThroughKnotsAtChordLengths) {
  const CubicSpline3 spline(kWiggle);
  double s = 0;
  for (std::size_t i = 0; i < kWiggle.size(); ++i) {
    if (i > 0) s += (kWiggle[i] - kWiggle[i - 1]).norm();
    EXPECT_NEAR(spline.KnotParameters()[i], s, 1e-12);
    EXPECT_TRUE(spline.Evaluate(s).isApprox(kWiggle[i], 1e-12)) << i;
  }
  EXPECT_NEAR(spline.Length(), s, 1e-12);
  // Clamped outside the range.
  EXPECT_TRUE(spline.Evaluate(-1).isApprox(kWiggle.front()));
  EXPECT_TRUE(spline.Evaluate(spline.Length() + 1).isApprox(kWiggle.back()));
}

TEST(CubicSpline3, MatchesHandSolvedThreePointSpline) {
  // Knots 0, h, 2h with h = √2; the one interior curvature solves
  // 4h·M1 = 6·((p2 - p1) - (p1 - p0))/h, so M1 = (0, -1.5, 0), and the
  // midpoint of the first segment is (p0 + p1)/2 - (3/8)·M1·h²/6.
  const CubicSpline3 spline({{0, 0, 0}, {1, 1, 0}, {2, 0, 0}});
  const double h = std::sqrt(2.0);
  EXPECT_TRUE(spline.SecondDerivative(h).isApprox(Eigen::Vector3d(0, -1.5, 0), 1e-12));
  EXPECT_TRUE(spline.Evaluate(h / 2).isApprox(Eigen::Vector3d(0.5, 0.6875, 0), 1e-12));
}

TEST(CubicSpline3, NaturalEndConditions) {
  const CubicSpline3 spline(kWiggle);
  EXPECT_LT(spline.SecondDerivative(0).norm(), 1e-12);
  EXPECT_LT(spline.SecondDerivative(spline.Length()).norm(), 1e-12);
  // Numerically too: one-sided second differences at the ends tend to zero.
  const double d = 1e-4;
  const Eigen::Vector3d start = (spline.Evaluate(2 * d) - 2 * spline.Evaluate(d) + spline.Evaluate(0)) / (d * d);
  const double l = spline.Length();
  const Eigen::Vector3d end = (spline.Evaluate(l - 2 * d) - 2 * spline.Evaluate(l - d) + spline.Evaluate(l)) / (d * d);
  EXPECT_LT(start.norm(), 0.05);
  EXPECT_LT(end.norm(), 0.05);
  EXPECT_GT(spline.SecondDerivative(spline.KnotParameters()[2]).norm(), 1.0);  // not trivially flat
}

TEST(CubicSpline3, TwiceContinuousAtInteriorKnots) {
  const CubicSpline3 spline(kWiggle);
  const double d = 1e-4;
  for (std::size_t i = 1; i + 1 < kWiggle.size(); ++i) {
    const double s = spline.KnotParameters()[i];
    auto p = [&](double x) { return spline.Evaluate(x); };
    // One-sided differences from either side of the knot (errors O(d)).
    const Eigen::Vector3d left1 = (3 * p(s) - 4 * p(s - d) + p(s - 2 * d)) / (2 * d);
    const Eigen::Vector3d right1 = (-3 * p(s) + 4 * p(s + d) - p(s + 2 * d)) / (2 * d);
    const Eigen::Vector3d left2 = (2 * p(s) - 5 * p(s - d) + 4 * p(s - 2 * d) - p(s - 3 * d)) / (d * d);
    const Eigen::Vector3d right2 = (2 * p(s) - 5 * p(s + d) + 4 * p(s + 2 * d) - p(s + 3 * d)) / (d * d);
    EXPECT_LT((left1 - right1).norm(), 1e-6) << i;
    EXPECT_LT((left2 - right2).norm(), 1e-2 * std::max(1.0, left2.norm())) << i;
    EXPECT_LT((left2 - spline.SecondDerivative(s)).norm(), 1e-2 * std::max(1.0, left2.norm())) << i;
  }
}

TEST(CubicSpline3, DerivativesMatchFiniteDifferences) {
  const CubicSpline3 spline(kWiggle);
  const double d = 1e-5;
  for (double s : {0.05, 0.4, 0.77, 1.1}) {
    const Eigen::Vector3d first = (spline.Evaluate(s + d) - spline.Evaluate(s - d)) / (2 * d);
    const Eigen::Vector3d second = (spline.Derivative(s + d) - spline.Derivative(s - d)) / (2 * d);
    EXPECT_LT((first - spline.Derivative(s)).norm(), 1e-7) << s;
    EXPECT_LT((second - spline.SecondDerivative(s)).norm(), 1e-5) << s;
  }
}

TEST(CubicSpline3, CollinearPointsGiveAStraightUnitSpeedLine) {
  const Eigen::Vector3d origin(1, -1, 0.5), direction = Eigen::Vector3d(1, 2, -2) / 3;
  std::vector<Eigen::Vector3d> points;
  for (double t : {0.0, 0.1, 0.5, 0.6, 1.4}) points.push_back(origin + t * direction);
  const CubicSpline3 spline(points);
  EXPECT_NEAR(spline.Length(), 1.4, 1e-12);
  for (double s : {0.0, 0.05, 0.33, 0.9, 1.4}) {
    EXPECT_TRUE(spline.Evaluate(s).isApprox(origin + s * direction, 1e-12)) << s;
    EXPECT_TRUE(spline.Derivative(s).isApprox(direction, 1e-9)) << s;
    EXPECT_LT(spline.SecondDerivative(s).norm(), 1e-9) << s;
  }
}

TEST(CubicSpline3, TwoPointsAndDuplicates) {
  const CubicSpline3 segment({{0, 0, 0}, {0, 2, 0}});
  EXPECT_TRUE(segment.Evaluate(0.5).isApprox(Eigen::Vector3d(0, 0.5, 0)));
  EXPECT_TRUE(segment.Derivative(1.0).isApprox(Eigen::Vector3d(0, 1, 0)));

  const CubicSpline3 clean(kWiggle);
  std::vector<Eigen::Vector3d> repeated;
  for (const auto& p : kWiggle) {
    repeated.push_back(p);
    repeated.push_back(p);
  }
  const CubicSpline3 merged(repeated);
  ASSERT_EQ(merged.Knots().size(), kWiggle.size());
  for (double s = 0; s <= clean.Length(); s += 0.05) {
    ASSERT_TRUE(merged.Evaluate(s).allFinite());
    EXPECT_TRUE(merged.Evaluate(s).isApprox(clean.Evaluate(s), 1e-12));
  }

  const CubicSpline3 point({{1, 2, 3}, {1, 2, 3}});
  EXPECT_EQ(point.Length(), 0.0);
  EXPECT_TRUE(point.Evaluate(0.3).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(point.Derivative(0.0), Eigen::Vector3d::Zero());
  const auto samples = point.Sample(3);
  ASSERT_EQ(samples.size(), 3u);
  EXPECT_TRUE(samples[2].isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(CubicSpline3, SamplesEvenlyIncludingEnds) {
  const CubicSpline3 spline(kWiggle);
  const auto samples = spline.Sample(5);
  ASSERT_EQ(samples.size(), 5u);
  EXPECT_TRUE(samples.front().isApprox(kWiggle.front()));
  EXPECT_TRUE(samples.back().isApprox(kWiggle.back()));
  EXPECT_TRUE(samples[2].isApprox(spline.Evaluate(spline.Length() / 2)));
  EXPECT_THROW(spline.Sample(1), Error);
}

TEST(CubicSpline3, BadInputIsAClearError) {
  EXPECT_THROW(CubicSpline3({}), Error);
  EXPECT_THROW(CubicSpline3({{0, 0, 0}, {NAN, 0, 0}}), Error);
}

Eigen::Quaterniond AboutAxis(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

TEST(Slerp, MidpointIsHalfTheAngleAboutTheSameAxis) {
  const Eigen::Quaterniond a = AboutAxis(0.2, {1, 0, 0});
  const Eigen::Quaterniond b = a * AboutAxis(1.0, {0, 1, 1});
  const Eigen::Quaterniond mid = Slerp(a, b, 0.5);
  EXPECT_NEAR(AngleBetween(a, mid), 0.5, 1e-12);
  EXPECT_NEAR(AngleBetween(mid, b), 0.5, 1e-12);
  EXPECT_NEAR(AngleBetween(mid, a * AboutAxis(0.5, {0, 1, 1})), 0.0, 1e-9);
  EXPECT_NEAR(AngleBetween(Slerp(a, b, 0.0), a), 0.0, 1e-9);
  EXPECT_NEAR(AngleBetween(Slerp(a, b, 1.0), b), 0.0, 1e-9);
}

TEST(Slerp, TakesTheShortPathForEitherSignOfTheTarget) {
  // 3 rad apart: q and -q are the same rotation, and the short way halves
  // 3 rad; the long way round would land 1.64 rad from a.
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b = AboutAxis(3.0, {0, 0, 1});
  Eigen::Quaterniond minus_b = b;
  minus_b.coeffs() = -b.coeffs();
  for (const auto& target : {b, minus_b}) {
    const Eigen::Quaterniond mid = Slerp(a, target, 0.5);
    EXPECT_NEAR(AngleBetween(a, mid), 1.5, 1e-12);
    EXPECT_NEAR(AngleBetween(mid, AboutAxis(1.5, {0, 0, 1})), 0.0, 1e-9);
  }
}

TEST(SampleRotations, PiecewiseSlerpClampedAndSignContinuous) {
  const Eigen::Quaterniond k0 = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond k1 = AboutAxis(1.0, {0, 0, 1});
  Eigen::Quaterniond k2 = AboutAxis(2.5, {0, 0, 1});
  k2.coeffs() = -k2.coeffs();  // given with the far sign
  const auto samples = SampleRotations({k0, k1, k2}, {0.0, 1.0, 3.0}, {-1.0, 0.5, 1.0, 2.0, 3.0, 9.0});
  ASSERT_EQ(samples.size(), 6u);
  const double expected_angle[] = {0.0, 0.5, 1.0, 1.75, 2.5, 2.5};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(AngleBetween(samples[i], AboutAxis(expected_angle[i], {0, 0, 1})), 0.0, 1e-9) << i;
    if (i > 0) EXPECT_GE(samples[i].dot(samples[i - 1]), 0.0) << i;
  }
}

TEST(SampleRotations, BadKeysAreAClearError) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EXPECT_THROW(SampleRotations({}, {}, {0.0}), Error);
  EXPECT_THROW(SampleRotations({q, q}, {0.0}, {0.0}), Error);
  EXPECT_THROW(SampleRotations({q, q}, {1.0, 1.0}, {0.0}), Error);
  EXPECT_THROW(SampleRotations({q, q}, {0.0, NAN}, {0.0}), Error);
  EXPECT_THROW(SampleRotations({q, Eigen::Quaterniond(0, 0, 0, 0)}, {0.0, 1.0}, {0.0}), Error);
  EXPECT_EQ(SampleRotations({q}, {0.0}, {5.0}).size(), 1u);
}

}  // namespace
}  // namespace spatialpin

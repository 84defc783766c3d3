#include "spatialpin/geometry/plane_fit.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// The normal's sign is arbitrary until oriented; fix it (largest component
// positive) so refits of similar point sets agree.
Plane Canonical(const Eigen::Vector3d& unit_normal, const Eigen::Vector3d& point_on_plane) {
  Eigen::Index largest = 0;
  unit_normal.cwiseAbs().maxCoeff(&largest);
  const Eigen::Vector3d n = unit_normal[largest] < 0 ? Eigen::Vector3d(-unit_normal) : unit_normal;
  return {n, -n.dot(point_on_plane)};
}

void CheckFinite(const std::vector<Eigen::Vector3d>& points, const char* what) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw Error(fmt::format("{}: point {} has a non-finite coordinate", what, i));
  }
}

std::vector<std::size_t> Inliers(const std::vector<Eigen::Vector3d>& points, const Plane& plane, double threshold_m) {
  std::vector<std::size_t> inliers;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::abs(plane.SignedDistance(points[i])) <= threshold_m) inliers.push_back(i);
  }
  return inliers;
}

}  // namespace

Plane FitPlaneLeastSquares(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) throw Error(fmt::format("plane fit: need at least 3 points, got {}", points.size()));
  CheckFinite(points, "plane fit");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d& eigenvalues = solver.eigenvalues();  // ascending
  // A plane needs spread in two directions; relative test so units do not matter.
  if (!(eigenvalues[1] > 1e-12 * eigenvalues[2])) {
    throw Error(fmt::format("plane fit: the {} points are (nearly) collinear or coincident", points.size()));
  }
  return Canonical(solver.eigenvectors().col(0), centroid);
}

PlaneFit FitPlaneRansac(const std::vector<Eigen::Vector3d>& points, const PlaneFitOptions& options) {
  const std::size_t n = points.size();
  if (n < 3) throw Error(fmt::format("RANSAC plane fit: need at least 3 points, got {}", n));
  if (!(options.threshold_m > 0) || !std::isfinite(options.threshold_m)) {
    throw Error(fmt::format("RANSAC plane fit: threshold_m must be positive and finite, got {}", options.threshold_m));
  }
  if (options.iterations < 1) throw Error(fmt::format("RANSAC plane fit: iterations must be >= 1, got {}", options.iterations));
  if (!(options.confidence > 0 && options.confidence <= 1)) {
    throw Error(fmt::format("RANSAC plane fit: confidence must be in (0, 1], got {}", options.confidence));
  }
  if (!(options.min_inlier_fraction >= 0 && options.min_inlier_fraction <= 1)) {
    throw Error(fmt::format("RANSAC plane fit: min_inlier_fraction must be in [0, 1], got {}", options.min_inlier_fraction));
  }
  CheckFinite(points, "RANSAC plane fit");
  const std::size_t required = std::max<std::size_t>(
      {3, options.min_inliers, static_cast<std::size_t>(std::ceil(options.min_inlier_fraction * static_cast<double>(n)))});

  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::size_t best_count = 0;
  Plane best;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const std::size_t i = pick(rng);
    std::size_t j = pick(rng);
    while (j == i) j = pick(rng);
    std::size_t k = pick(rng);
    while (k == i || k == j) k = pick(rng);
    const Eigen::Vector3d a = points[j] - points[i], b = points[k] - points[i];
    const Eigen::Vector3d normal = a.cross(b);
    if (!(normal.norm() > 1e-12 * a.norm() * b.norm())) continue;  // collinear sample
    const Plane candidate = Canonical(normal.normalized(), points[i]);
    std::size_t count = 0;
    for (const auto& p : points) count += std::abs(candidate.SignedDistance(p)) <= options.threshold_m;
    if (count > best_count) {
      best_count = count;
      best = candidate;
      // Samples needed to draw an all-inlier triple with the requested confidence.
      const double w = static_cast<double>(count) / static_cast<double>(n);
      const double needed = std::log(1 - options.confidence) / std::log(1 - w * w * w);
      if (static_cast<double>(iteration + 1) >= needed) break;
    }
  }
  auto not_enough = [&](std::size_t count) {
    return Error(fmt::format("RANSAC plane fit: no plane within {} m of at least {} of the {} points (best had {})",
                             options.threshold_m, required, n, count));
  };
  if (best_count < required) throw not_enough(best_count);

  // Refit on the consensus set; report the refined plane's own inliers.
  std::vector<Eigen::Vector3d> inlier_points;
  for (std::size_t i : Inliers(points, best, options.threshold_m)) inlier_points.push_back(points[i]);
  PlaneFit fit;
  fit.plane = FitPlaneLeastSquares(inlier_points);
  fit.inliers = Inliers(points, fit.plane, options.threshold_m);
  if (fit.inliers.size() < required) throw not_enough(fit.inliers.size());
  if (options.orient_toward) fit.plane = fit.plane.OrientedToward(*options.orient_toward);
  double sum_sq = 0;
  for (std::size_t i : fit.inliers) sum_sq += std::pow(fit.plane.SignedDistance(points[i]), 2);
  fit.rms_m = std::sqrt(sum_sq / static_cast<double>(fit.inliers.size()));
  return fit;
}

namespace {
constexpr double kSlabBands = 3.0;
constexpr double kSlabPerDepth = 0.02;
// A later plane must be large too: a plane through scattered clutter can
// face any way.
constexpr double kMinShareOfLargest = 0.05;
}  // namespace

std::vector<PlaneFit> FitLargePlanes(const std::vector<Eigen::Vector3d>& points, const PlaneFitOptions& options,
                                     int max_planes, bool stop_at_up_facing) {
  PlaneFitOptions o = options;
  o.orient_toward = Eigen::Vector3d::Zero();
  std::vector<std::size_t> left(points.size());
  for (std::size_t i = 0; i < left.size(); ++i) left[i] = i;
  std::vector<PlaneFit> planes;
  for (int k = 0; k < std::max(1, max_planes); ++k) {
    std::vector<Eigen::Vector3d> rest;
    for (std::size_t i : left) rest.push_back(points[i]);
    o.seed = options.seed + k;
    PlaneFit fit;
    try {
      fit = FitPlaneRansac(rest, o);
    } catch (const Error&) {
      if (planes.empty()) throw;
      break;
    }
    for (std::size_t& i : fit.inliers) i = left[i];
    if (!planes.empty() && fit.inliers.size() < kMinShareOfLargest * planes.front().inliers.size()) break;
    planes.push_back(fit);
    if (stop_at_up_facing && FacesUpInImage(fit.plane.normal)) break;
    // A depth sensor's noise grows with distance: a far wall is a slab thicker
    // than the inlier band, and its next slab is no new plane.
    const Plane found = fit.plane;
    std::erase_if(left, [&](std::size_t i) {
      return std::abs(found.SignedDistance(points[i])) <=
             std::max(kSlabBands * options.threshold_m, kSlabPerDepth * std::abs(points[i].z()));
    });
    if (left.size() < 3) break;
  }
  return planes;
}

PlaneFit FitSupportPlaneRansac(const std::vector<Eigen::Vector3d>& points, const PlaneFitOptions& options,
                               int max_planes) {
  std::vector<PlaneFit> planes = FitLargePlanes(points, options, max_planes, true);
  return FacesUpInImage(planes.back().plane.normal) ? std::move(planes.back()) : std::move(planes.front());
}

}  // namespace spatialpin

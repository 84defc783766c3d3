#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace spatialpin {

// The plane n·p + d = 0 with a unit normal n; SignedDistance is positive on
// the side the normal points to.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;

  double SignedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
  Eigen::Vector3d Project(const Eigen::Vector3d& p) const { return p - SignedDistance(p) * normal; }
  Plane Flipped() const { return {-normal, -offset}; }
  // This plane or its flip, whichever has `p` on its positive side (this plane
  // when p lies on it).
  Plane OrientedToward(const Eigen::Vector3d& p) const { return SignedDistance(p) < 0 ? Flipped() : *this; }
};

struct PlaneFitOptions {
  double threshold_m = 0.01;  // inlier band: |signed distance| <= threshold_m
  int iterations = 1000;      // upper bound on RANSAC samples
  // RANSAC stops early once a sample of three inliers has been drawn with
  // this probability, judged from the best inlier ratio so far.
  double confidence = 0.999;
  std::uint64_t seed = 0;
  std::size_t min_inliers = 3;      // absolute floor (never below 3)
  double min_inlier_fraction = 0.0;  // floor as a fraction of all points
  // Flip the normal so that this point (e.g. the camera at the origin) lies
  // on its positive side: a support plane's normal then faces the camera.
  std::optional<Eigen::Vector3d> orient_toward;
};

struct PlaneFit {
  Plane plane;
  std::vector<std::size_t> inliers;  // ascending indices into the input
  double rms_m = 0.0;                // RMS distance of the inliers to the plane
};

// Least-squares plane through all points (centroid and the smallest
// eigenvector of their covariance). Throws spatialpin::Error for fewer than 3
// points, non-finite coordinates or (nearly) collinear points.
Plane FitPlaneLeastSquares(const std::vector<Eigen::Vector3d>& points);

// RANSAC over 3-point samples drawn with std::mt19937_64(options.seed), then a
// least-squares refit on the inliers; the reported inliers are those of the
// refined plane. Same input and seed, same output. Throws spatialpin::Error
// for fewer than 3 points, bad options, non-finite coordinates, or when no
// plane gathers enough inliers.
PlaneFit FitPlaneRansac(const std::vector<Eigen::Vector3d>& points, const PlaneFitOptions& options = {});

// A floor or table seen from above the horizon: its camera-facing normal
// points up in the image (camera y is down).
inline bool FacesUpInImage(const Eigen::Vector3d& camera_facing_normal) { return camera_facing_normal.y() < -0.5; }

// The large planes, fitted one after another on what the earlier ones left
// as described below (each with at least 5 % of the first one's inliers),
// in order, normals toward the camera; with stop_at_up_facing, up to the
// first that faces up in the image. Throws spatialpin::Error like
// FitPlaneRansac when not even one plane fits.
std::vector<PlaneFit> FitLargePlanes(const std::vector<Eigen::Vector3d>& points, const PlaneFitOptions& options = {},
                                     int max_planes = 5, bool stop_at_up_facing = false);

// The plane things stand on, in camera coordinates with the camera at the
// origin. Indoors several large planes are usual (floor, walls, a table),
// and a wall often holds more points than the floor in front of it: planes
// are fitted one after another on what the earlier ones left (up to
// `max_planes`, seeds options.seed + k, each taking a slab as thick as the
// sensor's noise), and the first one that faces up in the image wins, else
// the first, largest one (a table seen straight from above). Planes with
// under 5 % of the largest one's inliers do not count. Its normal faces
// the camera and its inliers index `points`.
// Throws spatialpin::Error like FitPlaneRansac when not even one plane fits.
PlaneFit FitSupportPlaneRansac(const std::vector<Eigen::Vector3d>& points, const PlaneFitOptions& options = {},
                               int max_planes = 5);

}  // namespace spatialpin

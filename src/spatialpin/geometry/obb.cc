#include "spatialpin/geometry/obb.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include "spatialpin/geometry/obb_cgal.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

void CheckPoints(const std::vector<Eigen::Vector3d>& points, const char* what) {
  if (points.empty()) throw Error(fmt::format("{}: no points", what));
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw Error(fmt::format("{}: point {} has a non-finite coordinate", what, i));
  }
}

void CheckAxes(const Eigen::Matrix3d& axes, const char* what) {
  if (!axes.allFinite() || !(axes.transpose() * axes).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
    throw Error(fmt::format("{}: box axes are not orthonormal", what));
  }
}

// Largest-magnitude component positive: a deterministic sign for an eigenvector.
Eigen::Vector3d SignCanonical(const Eigen::Vector3d& v) {
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  return v[largest] < 0 ? Eigen::Vector3d(-v) : v;
}

// Covariance eigen-decomposition of the points (ascending eigenvalues).
Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> PrincipalAxes(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - mean) * (p - mean).transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance);
}

}  // namespace

std::array<Eigen::Vector3d, 8> OrientedBox::Corners() const {
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) {
    Eigen::Vector3d local;
    for (int i = 0; i < 3; ++i) local[i] = ((k >> i) & 1 ? 0.5 : -0.5) * extents[i];
    corners[k] = center + axes * local;
  }
  return corners;
}

bool OrientedBox::Contains(const Eigen::Vector3d& p, double tolerance_m) const {
  const Eigen::Vector3d local = ToLocal(p).cwiseAbs();
  return (local.array() <= 0.5 * extents.array() + tolerance_m).all();
}

OrientedBox OrientedBox::Transformed(const Rigid3& b_from_a) const {
  return {b_from_a * center, b_from_a.RotationMatrix() * axes, extents};
}

OrientedBox OrientedBox::Transformed(const Sim3& b_from_a) const {
  return {b_from_a * center, b_from_a.rotation.toRotationMatrix() * axes, b_from_a.scale * extents};
}

OrientedBox FitBoxWithAxes(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes) {
  CheckPoints(points, "box fit");
  CheckAxes(axes, "box fit");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& p : points) {
    const Eigen::Vector3d local = axes.transpose() * p;
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  return {axes * (0.5 * (lo + hi)), axes, hi - lo};
}

OrientedBox MinimalObb(const std::vector<Eigen::Vector3d>& points, unsigned int seed) {
  CheckPoints(points, "minimal OBB");
  if (points.size() < 4) return PcaObb(points);
  // Flat and thin sets give every candidate box zero volume, so CGAL's volume
  // search cannot rank them: a line's box is its PCA box, and a planar set
  // gets its minimum-area rectangle in the plane.
  const auto principal = PrincipalAxes(points);
  const Eigen::Vector3d& variance = principal.eigenvalues();
  const double flat = 1e-12 * variance[2];
  if (variance[1] <= flat) return PcaObb(points);
  if (variance[0] <= flat) {
    const Eigen::Vector3d u = principal.eigenvectors().col(2), v = principal.eigenvectors().col(1);
    const Eigen::Vector3d normal = u.cross(v);
    std::vector<Eigen::Vector2d> in_plane;
    in_plane.reserve(points.size());
    for (const auto& p : points) in_plane.emplace_back(u.dot(p), v.dot(p));
    const Eigen::Vector2d side = internal::CgalMinimalRectangleDirection(in_plane);
    Eigen::Matrix3d axes;
    axes.col(0) = side.x() * u + side.y() * v;
    axes.col(1) = normal.cross(axes.col(0));
    axes.col(2) = normal;
    return FitBoxWithAxes(points, axes);
  }
  return FitBoxWithAxes(points, internal::CgalMinimalBoxAxes(points, seed));
}

OrientedBox PcaObb(const std::vector<Eigen::Vector3d>& points) {
  CheckPoints(points, "PCA OBB");
  const auto principal = PrincipalAxes(points);
  Eigen::Matrix3d axes;
  axes.col(0) = SignCanonical(principal.eigenvectors().col(2));
  axes.col(1) = SignCanonical(principal.eigenvectors().col(1));
  axes.col(2) = axes.col(0).cross(axes.col(1));
  return FitBoxWithAxes(points, axes);
}

// Why step 3 of the rule cannot fire for orthonormal axes: let M be the
// permuted, signed matrix (columns = local axes), orthogonal with a
// non-negative diagonal, and suppose det M = -1. Its eigenvalues are then -1
// and e^{±iθ}, so the chosen permutation's score Σ|M_ii| = trace M <= 1. Each
// entry of a 3×3 matrix lies on two of the six permutations, so the scores
// sum to 2 Σ|M_ij| >= 2 Σ M_ij² = 6 and the best score is >= 1 — equal only
// if every entry is 0 or ±1, i.e. M is a signed permutation whose best score
// is 3. Hence det M = +1. The flip stays as the rule's guarantee under ties
// and rounding.
ObjectAxes AssignObjectAxes(const OrientedBox& box) {
  if (!box.center.allFinite() || !box.extents.allFinite()) throw Error("object axes: the box is not finite");
  CheckAxes(box.axes, "object axes");
  std::array<int, 3> permutation = {0, 1, 2};
  std::array<int, 3> best = permutation;
  double best_score = -1;
  do {  // lexicographic order, identity first
    double score = 0;
    for (int i = 0; i < 3; ++i) score += std::abs(box.axes(i, permutation[i]));
    if (score > best_score + 1e-12) {
      best_score = score;
      best = permutation;
    }
  } while (std::next_permutation(permutation.begin(), permutation.end()));

  ObjectAxes out;
  out.center = box.center;
  out.box_column = best;
  Eigen::Vector3d alignment;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d axis = box.axes.col(best[i]);
    const double dot = axis[i];  // cosine with world axis i
    out.rotation.col(i) = dot < 0 ? Eigen::Vector3d(-axis) : axis;
    alignment[i] = std::abs(dot);
    out.size[i] = box.extents[best[i]];
  }
  if (out.rotation.determinant() < 0) {
    Eigen::Index weakest = 0;
    alignment.minCoeff(&weakest);
    out.rotation.col(weakest) = -out.rotation.col(weakest);
  }
  return out;
}

ObjectAxes AssignObjectAxes(const OrientedBox& box, const Rigid3& world_from_frame) {
  return AssignObjectAxes(box.Transformed(world_from_frame));
}

double TiltFromVertical(const Eigen::Matrix3d& world_from_object) {
  const Eigen::Vector3d z = world_from_object.col(2).normalized();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

}  // namespace spatialpin

#include "spatialpin/geometry/interpolation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

CubicSpline3::CubicSpline3(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw Error("cubic spline: no points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw Error(fmt::format("cubic spline: point {} has a non-finite coordinate", i));
    // A repeated point would make a zero-length segment and divide by zero.
    if (!knots_.empty() && (points[i] - knots_.back()).norm() <= 1e-12) continue;
    s_.push_back(knots_.empty() ? 0.0 : s_.back() + (points[i] - knots_.back()).norm());
    knots_.push_back(points[i]);
  }
  const std::size_t n = knots_.size();
  curvature_.assign(n, Eigen::Vector3d::Zero());
  if (n < 3) return;  // a segment or a point: no curvature

  // Continuity of the first derivative at each interior knot gives a
  // tridiagonal system in the interior curvatures (ends fixed at zero),
  // solved by the Thomas algorithm: diagonally dominant, so no pivoting.
  std::vector<double> diagonal(n, 0.0), upper(n, 0.0);
  std::vector<Eigen::Vector3d> rhs(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = s_[i] - s_[i - 1], h1 = s_[i + 1] - s_[i];
    diagonal[i] = 2 * (h0 + h1);
    upper[i] = h1;
    rhs[i] = 6 * ((knots_[i + 1] - knots_[i]) / h1 - (knots_[i] - knots_[i - 1]) / h0);
    if (i > 1) {  // eliminate the sub-diagonal entry h0 against row i - 1
      const double factor = h0 / diagonal[i - 1];
      diagonal[i] -= factor * upper[i - 1];
      rhs[i] -= factor * rhs[i - 1];
    }
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    curvature_[i] = (rhs[i] - upper[i] * curvature_[i + 1]) / diagonal[i];
  }
}

CubicSpline3::Local CubicSpline3::Locate(double s) const {
  const double clamped = std::clamp(s, 0.0, Length());
  const auto it = std::upper_bound(s_.begin(), s_.end(), clamped);
  const std::size_t i = std::min<std::size_t>(it - s_.begin(), s_.size() - 1) - 1;
  const double h = s_[i + 1] - s_[i];
  const double b = (clamped - s_[i]) / h;
  return {i, h, 1 - b, b};
}

Eigen::Vector3d CubicSpline3::Evaluate(double s) const {
  if (knots_.size() == 1) return knots_[0];
  const Local l = Locate(s);
  return l.a * knots_[l.i] + l.b * knots_[l.i + 1] +
         ((l.a * l.a * l.a - l.a) * curvature_[l.i] + (l.b * l.b * l.b - l.b) * curvature_[l.i + 1]) * (l.h * l.h / 6);
}

Eigen::Vector3d CubicSpline3::Derivative(double s) const {
  if (knots_.size() == 1) return Eigen::Vector3d::Zero();
  const Local l = Locate(s);
  return (knots_[l.i + 1] - knots_[l.i]) / l.h +
         ((1 - 3 * l.a * l.a) * curvature_[l.i] + (3 * l.b * l.b - 1) * curvature_[l.i + 1]) * (l.h / 6);
}

Eigen::Vector3d CubicSpline3::SecondDerivative(double s) const {
  if (knots_.size() == 1) return Eigen::Vector3d::Zero();
  const Local l = Locate(s);
  return l.a * curvature_[l.i] + l.b * curvature_[l.i + 1];
}

std::vector<Eigen::Vector3d> CubicSpline3::Sample(int count) const {
  if (count < 2) throw Error(fmt::format("cubic spline: need at least 2 samples, got {}", count));
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(count);
  for (int k = 0; k < count; ++k) samples.push_back(Evaluate(Length() * k / (count - 1)));
  return samples;
}

Eigen::Quaterniond Slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t) {
  // Eigen's slerp negates b when a·b < 0, which is the shorter arc.
  return a.normalized().slerp(t, b.normalized()).normalized();
}

std::vector<Eigen::Quaterniond> SampleRotations(const std::vector<Eigen::Quaterniond>& keys,
                                                const std::vector<double>& key_parameters,
                                                const std::vector<double>& at) {
  if (keys.empty()) throw Error("rotation sampling: no key rotations");
  if (keys.size() != key_parameters.size()) {
    throw Error(fmt::format("rotation sampling: {} key rotations but {} key parameters", keys.size(), key_parameters.size()));
  }
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!keys[i].coeffs().allFinite() || keys[i].norm() < 1e-12) {
      throw Error(fmt::format("rotation sampling: key rotation {} is not a finite non-zero quaternion", i));
    }
    if (!std::isfinite(key_parameters[i]) || (i > 0 && !(key_parameters[i] > key_parameters[i - 1]))) {
      throw Error(fmt::format("rotation sampling: key parameter {} ({}) is not finite and greater than the previous one",
                              i, key_parameters[i]));
    }
  }
  std::vector<Eigen::Quaterniond> samples;
  samples.reserve(at.size());
  for (double t : at) {
    if (std::isnan(t)) throw Error("rotation sampling: a sample parameter is NaN");
    Eigen::Quaterniond q;
    if (keys.size() == 1 || t <= key_parameters.front()) {
      q = keys.front().normalized();
    } else if (t >= key_parameters.back()) {
      q = keys.back().normalized();
    } else {
      const std::size_t i = std::upper_bound(key_parameters.begin(), key_parameters.end(), t) - key_parameters.begin() - 1;
      q = Slerp(keys[i], keys[i + 1], (t - key_parameters[i]) / (key_parameters[i + 1] - key_parameters[i]));
    }
    if (!samples.empty() && samples.back().dot(q) < 0) q.coeffs() = -q.coeffs();
    samples.push_back(q);
  }
  return samples;
}

}  // namespace spatialpin

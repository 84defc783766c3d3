#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spatialpin {

// Natural cubic spline through 3D points (second derivative zero at both
// ends), parameterised by cumulative chord length: s runs from 0 at the first
// point to Length() at the last, in metres, so s is close to arc length and
// Derivative() is close to unit length. Consecutive points closer than 1e-12 m
// are merged; two distinct points give a straight segment and a single one a
// constant curve. Queries outside [0, Length()] are clamped to it.
class CubicSpline3 {
 public:
  // Throws spatialpin::Error for no points or a non-finite coordinate.
  explicit CubicSpline3(const std::vector<Eigen::Vector3d>& points);

  double Length() const { return s_.back(); }
  const std::vector<Eigen::Vector3d>& Knots() const { return knots_; }  // after merging
  const std::vector<double>& KnotParameters() const { return s_; }

  Eigen::Vector3d Evaluate(double s) const;
  Eigen::Vector3d Derivative(double s) const;        // d/ds
  Eigen::Vector3d SecondDerivative(double s) const;  // d²/ds²
  // `count` >= 2 points evenly spaced in s, both ends included.
  std::vector<Eigen::Vector3d> Sample(int count) const;

 private:
  struct Local {  // s inside segment i: weights a (knot i) and b (knot i + 1)
    std::size_t i;
    double h, a, b;
  };
  Local Locate(double s) const;

  std::vector<Eigen::Vector3d> knots_;
  std::vector<double> s_;                   // chord-length parameter of each knot
  std::vector<Eigen::Vector3d> curvature_;  // second derivative at each knot
};

// Spherical linear interpolation along the shorter arc (q and -q are the same
// rotation, so b is used with the sign nearer a): t = 0 gives a, t = 1 gives
// b as a rotation. Inputs are normalised first.
Eigen::Quaterniond Slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t);

// Piecewise slerp through key rotations held at strictly increasing
// parameters, evaluated at each parameter of `at` (clamped to the key range).
// Consecutive outputs are signed into one hemisphere (non-negative dot) so
// that a consumer interpolating the components (e.g. a glTF animation) does
// not swing the long way. Throws spatialpin::Error for empty or mismatched
// keys, or parameters that are not finite and strictly increasing.
std::vector<Eigen::Quaterniond> SampleRotations(const std::vector<Eigen::Quaterniond>& keys,
                                                const std::vector<double>& key_parameters,
                                                const std::vector<double>& at);

}  // namespace spatialpin

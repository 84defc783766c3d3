#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "spatialpin/geometry/rigid3.h"

namespace spatialpin {

// A box with orthonormal axes. Nothing here assumes an order or handedness of
// the axes; AssignObjectAxes gives them the object-frame meaning.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: unit axes
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();   // full side lengths along each column, metres

  double Volume() const { return extents.prod(); }
  // Corner k sits at center + Σ_i s_i · extents_i / 2 · axes.col(i), where
  // s_i = +1 when bit i of k is set and -1 otherwise.
  std::array<Eigen::Vector3d, 8> Corners() const;
  // Coordinates of p along the axes, relative to the centre.
  Eigen::Vector3d ToLocal(const Eigen::Vector3d& p) const { return axes.transpose() * (p - center); }
  // Inside or on the surface, with `tolerance_m` of slack on every face.
  bool Contains(const Eigen::Vector3d& p, double tolerance_m = 1e-9) const;
  // The same box expressed in frame b, given this box in frame a.
  OrientedBox Transformed(const Rigid3& b_from_a) const;
  OrientedBox Transformed(const Sim3& b_from_a) const;
};

// The smallest box with the given orthonormal axes that holds every point.
OrientedBox FitBoxWithAxes(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes);

// The minimum-volume box (CGAL::oriented_bounding_box: convex hull, then an
// evolutionary search with Nelder–Mead refinement), repeatable for a seed.
// Axes are right-handed in no particular order. Fewer than 4 points fall back
// to PcaObb (CGAL needs 4); collinear sets get their PCA box and coplanar ones
// their minimum-area rectangle with zero thickness. Throws spatialpin::Error
// for no points or non-finite coordinates.
OrientedBox MinimalObb(const std::vector<Eigen::Vector3d>& points, unsigned int seed = 0);

// Box along the principal axes of the points' covariance, largest variance
// first, right-handed, each of the first two axes signed so that its largest
// component is positive. Fast but loose when the points are unevenly spread.
OrientedBox PcaObb(const std::vector<Eigen::Vector3d>& points);

// A box given the meaning of object axes (DESIGN.md, "Object axes").
struct ObjectAxes {
  // world_from_object rotation: columns are local x, y, z in world, det +1.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // W×D×H: extents along local x, y, z, metres
  std::array<int, 3> box_column = {0, 1, 2};         // local axis i is ± box.axes.col(box_column[i])

  Rigid3 WorldFromObject() const { return Rigid3(rotation, center); }
  OrientedBox Box() const { return {center, rotation, size}; }
};

// Assigns the box axes (given in world coordinates) to local x/y/z:
//  1. the permutation maximising Σ_i |cos(box axis assigned to i, world axis i)|
//     over all six; ties (within 1e-12) go to the earlier permutation in
//     lexicographic order, so the identity wins any tie it is part of;
//  2. each axis signed toward its world axis (non-negative dot product);
//  3. if the frame is then left-handed, the axis with the smallest |dot| is
//     flipped: any single flip restores handedness, and flipping the weakest
//     loses the least alignment. For orthonormal input step 3 never fires
//     (proof in obb.cc), so every local axis keeps a non-negative dot.
// Extents follow the permutation. Throws spatialpin::Error when the axes are
// not orthonormal or the box is not finite.
ObjectAxes AssignObjectAxes(const OrientedBox& box_world);
// The same for a box expressed in another frame (e.g. the camera's).
ObjectAxes AssignObjectAxes(const OrientedBox& box, const Rigid3& world_from_frame);

// Angle in radians between the object's local z (column 2 of a
// world_from_object rotation) and world up (+z).
double TiltFromVertical(const Eigen::Matrix3d& world_from_object);

}  // namespace spatialpin

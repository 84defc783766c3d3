#pragma once

#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

struct DepthLiftOptions {
  int max_grid = 96;          // the mask is sampled on at most max_grid x max_grid pixels
  int erode_px = 0;           // drop edge pixels (real sensors mix object and background there)
  double outlier_mads = 5.0;  // depths further than this many MADs from the median are dropped...
  double outlier_floor_m = 0.03;  // ...but never closer than this
  // A border pixel without usable depth takes the nearest usable pixel's
  // depth when that is within this fraction of the mask's longer side.
  double rim_fill_fraction = 0.15;
  // The support plane in camera coordinates (unit normal toward the camera
  // side, offset): completed points that fall below it are moved onto it, as
  // nothing of a resting object is under the table.
  std::optional<Eigen::Vector4d> support_plane_camera;
  // The object's whole silhouette (the occlusion-free mask, CV_8U, the depth's
  // size), when known: a point dropped toward the plane stops where the
  // silhouette ends below it, if that is well above the plane (a lamp on a
  // night stand ends at the stand's top, not on the floor behind it); one
  // ending just above the plane ends at the contact. Empty: no bound.
  cv::Mat silhouette;
  // How the hidden side is completed (chosen by the measured size error on
  // real frames, README "Real RGB-D perception"):
  //   kCentral: central symmetry about the rim centre, clamped to the plane;
  //   kSupported: with a support plane, the same mirrored points, and every
  //     point dropped along gravity onto the plane (the object rests on it),
  //     each kept only where the sensor's ray to it is blocked at or before
  //     it (the visible surface, an occluder, no depth): where the ray saw
  //     past it, nothing is there. Without a plane it is kCentral. (Mirroring
  //     about the vertical axis instead measured worse: a leaning box is
  //     centrally symmetric, not mirror symmetric about the vertical.)
  // kSupported also extends the object back to the surface seen around it
  // (a wall, a headboard: the night stand against it) when that lies within
  // back_reach_per_width of the object's visible width behind its front and
  // makes up back_min_share of its surroundings (a ring back_ring_fraction of
  // the mask's size outside it, above the plane by back_min_height_m, not
  // nearer than the object) and most of what is seen beyond it. Those back
  // points are not mirrored: the centre lies on the seen front, so a mirrored
  // back point would lie in front of it. 0 reach: never.
  double back_reach_per_width = 1.0;
  double back_min_share = 0.4;
  double back_min_height_m = 0.05;
  double back_ring_fraction = 0.05;
  enum class Completion { kCentral, kSupported };
  Completion completion = Completion::kSupported;
};

// Reconstructs an object from its masked metric depth alone, in the camera
// frame: the visible surface points, completed behind (options.completion)
// about the object's centre (estimated as the mean of the visible rim, the
// points on the mask's border, which for a centrally symmetric body surround
// its centre; each rim depth is first extrapolated to the true silhouette,
// which a smooth body's border pixel sees in front of), meshed as their
// closed convex hull. Throws spatialpin::Error
// when the mask has too few pixels with valid depth.
TriangleMesh DepthLift(const PinholeCamera& camera, const cv::Mat& mask, const cv::Mat& depth_m,
                       const DepthLiftOptions& options = {});

}  // namespace spatialpin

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
  // The support plane in camera coordinates (unit normal toward the camera
  // side, offset): completed points that fall below it are moved onto it, as
  // nothing of a resting object is under the table.
  std::optional<Eigen::Vector4d> support_plane_camera;
};

// Reconstructs an object from its masked metric depth alone, in the camera
// frame: the visible surface points, completed behind by central symmetry
// about the object's centre (estimated as the mean of the visible rim, the
// points on the mask's border, which for a centrally symmetric body surround
// its centre; each rim depth is first extrapolated to the true silhouette,
// which a smooth body's border pixel sees in front of), meshed as their
// closed convex hull. Throws spatialpin::Error
// when the mask has too few pixels with valid depth.
TriangleMesh DepthLift(const PinholeCamera& camera, const cv::Mat& mask, const cv::Mat& depth_m,
                       const DepthLiftOptions& options = {});

}  // namespace spatialpin

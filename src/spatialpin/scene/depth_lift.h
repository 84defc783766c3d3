#pragma once

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

struct DepthLiftOptions {
  int max_grid = 96;          // the mask is sampled on at most max_grid x max_grid pixels
  int erode_px = 1;           // drop edge pixels, whose depth mixes object and background
  double outlier_mads = 5.0;  // depths further than this many MADs from the median are dropped...
  double outlier_floor_m = 0.03;  // ...but never closer than this
};

// Reconstructs an object from its masked metric depth alone, in the camera
// frame: the visible surface points, completed behind by central symmetry
// about the object's centre (estimated as the mean of the visible rim, the
// points on the mask's border, which for a centrally symmetric body surround
// its centre), meshed as their closed convex hull. Throws spatialpin::Error
// when the mask has too few pixels with valid depth.
TriangleMesh DepthLift(const PinholeCamera& camera, const cv::Mat& mask, const cv::Mat& depth_m,
                       const DepthLiftOptions& options = {});

}  // namespace spatialpin

#pragma once

#include <opencv2/core.hpp>

#include "spatialpin/scene/scene.h"

namespace spatialpin {

struct AxesOverlayOptions {
  double min_half_length_m = 0.03;  // shortest drawn axis, so thin objects still show all three
  int thickness_px = 2;
  double arrow_head_px = 9;
  double near_m = 0.01;             // segments are clipped to camera z >= near_m
};

// The paper's visualised object axes (Fig. 2B): a copy of `bgr` (CV_8UC3, the
// scene camera's size) with, for every ok object, its local x, y, z axes drawn
// from the projected 3D centre as red, green and blue arrows (BGR (0,0,255),
// (0,255,0), (255,0,0)). Each axis runs from the centre to centre + axis ×
// max(half the extent along it, min_half_length_m). A segment partly behind
// the camera is cut at the near plane and drawn without its arrow head (its
// end is not visible); one wholly behind is skipped. The object's id is
// written beside the centre in white with a black outline when the centre is
// in front of the camera. Throws spatialpin::Error for a wrong image type or
// size.
cv::Mat DrawObjectAxes(const cv::Mat& bgr, const Scene& scene, const AxesOverlayOptions& options = {});

}  // namespace spatialpin

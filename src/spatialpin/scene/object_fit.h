#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// What the image says about one object.
struct ObjectObservation {
  PinholeCamera camera;
  cv::Mat shape_mask;    // occlusion-free mask, CV_8U 0/255, full image
  cv::Mat visible_mask;  // visible pixels of the object; empty = use shape_mask
  cv::Mat depth_m;       // full-image metric depth (CV_32F, 0 invalid); empty when none
};

// The paper's Eq. 7: the ray from the camera through the mask centre, at the
// object's metric depth d. Depth is perpendicular (camera z), so the point is
// BackProject(centre, d), i.e. ray length d / cos(angle to the optical axis).
// d is the median depth over the eroded interior of the visible mask (robust
// to edge pixels and holes), not one pixel.
struct Placement {
  Eigen::Vector2d mask_center_px;
  double depth_m = 0;
  Eigen::Vector3d center_camera;
};
Placement RaycastPlacement(const ObjectObservation& obs);

struct FitOptions {
  bool align_depth = true;       // move along the ray so the rendered surface meets the measured depth
  bool refine_pose = true;       // local search of rotation and translation against mask and depth
  int max_scale_iterations = 10; // the paper calibrates once; we repeat until within tolerance
  double scale_tolerance = 0.01;
  // The calibrated scale stays within [1 / max_scale_ratio, max_scale_ratio]
  // of the initial one (0: unbounded).
  double max_scale_ratio = 0;
  // When positive, the scale grows at most this much (shrinking stays
  // bounded by max_scale_ratio).
  double max_scale_growth = 0;
  int roi_px = 160;              // ROI side for the refinement renders
  int refine_hypotheses = 3;
};

struct FitResult {
  Sim3 camera_from_object;       // scale = the calibrated scale
  Placement placement;
  double scale_ratio = 1.0;      // product of the calibration ratios applied
  int scale_iterations = 0;
  double final_iou = 0;
  double final_cost = 0;         // 1 - IoU, plus the normalised depth residual when depth is known
  int hypothesis = 0;            // index of the winning rotation hypothesis
};

// Places `mesh_object` (centred at its bounding-box centre, object frame) with
// the given rotation and initial scale into the camera frame: Eq. 7, then
// depth alignment and pose refinement (when depth is available; these go
// beyond the paper, whose Eq. 7 puts the centre on the visible surface), then
// scale calibration by contour arc length until the ratio is within tolerance.
// Several rotation hypotheses (e.g. TemplatePose::hypotheses) are each placed
// and scored against mask and depth; the best `refine_hypotheses` are refined
// and the lowest cost wins.
FitResult FitObject(const TriangleMesh& mesh_object, const std::vector<Eigen::Quaterniond>& rotation_hypotheses,
                    double initial_scale, const ObjectObservation& obs, const FitOptions& options = {});

// Scale calibration alone (appendix, "Object Scale Calibration"): repeatedly
// scales the object about its centre by arcLength(mask contour) /
// arcLength(rendered contour). Returns the total ratio and iterations used.
struct ScaleCalibration {
  double ratio = 1.0;
  int iterations = 0;
};
ScaleCalibration CalibrateScale(const TriangleMesh& mesh_object, Sim3& camera_from_object, const ObjectObservation& obs,
                                const FitOptions& options = {});

// Length of the largest external contour of a binary mask, in pixels.
double ContourArcLength(const cv::Mat& mask);

}  // namespace spatialpin

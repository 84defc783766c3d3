#pragma once

#include <vector>

#include "spatialpin/models/segmenter.h"

namespace spatialpin {

struct BoxDepthOptions {
  // Points closer than this to the support plane belong to it.
  double min_height_m = 0.006;
  // Neighbouring pixels are one surface when their depths differ by less than
  // max(step_abs_m, step_rel × depth): an occluder's silhouette is a jump.
  double step_abs_m = 0.01;
  double step_rel = 0.02;
  int min_component_px = 20;  // smaller depth islands are noise
  int open_radius_px = 1;     // morphological opening of the result (0 = none)
  PlaneFitOptions plane_fit;  // for the support plane when the prompt has none
  int plane_stride_px = 4;    // the plane fit samples every n-th pixel
};

// The support plane (camera frame, normal toward the camera) fitted by RANSAC
// to the valid depth pixels outside `exclude` (the objects' boxes), chosen
// among the large planes there by FitSupportPlaneRansac. Throws
// spatialpin::Error when too few pixels remain or no plane fits.
Plane FitSupportPlane(const cv::Mat& depth_m, const PinholeCamera& camera, const std::vector<cv::Rect>& exclude,
                      const PlaneFitOptions& options = {}, int stride_px = 4);

// The camera points those fits sample: every stride_px-th valid depth pixel
// outside `exclude`. Throws spatialpin::Error on a depth of the wrong size.
std::vector<Eigen::Vector3d> PlaneFitPoints(const cv::Mat& depth_m, const PinholeCamera& camera,
                                            const std::vector<cv::Rect>& exclude, int stride_px = 4);

// Classical box + depth segmentation: inside the box, the pixels with valid
// depth that stand above the support plane, split into depth-connected
// components; the component whose bounding box best fills the prompt box is
// the object, joined by further components at its depth that make the fill
// better (an object cut in two by a thin occluder).
class BoxDepthSegmenter : public Segmenter {
 public:
  explicit BoxDepthSegmenter(BoxDepthOptions options = {});

  std::string Name() const override { return "box-depth"; }
  // Throws spatialpin::Error without box, depth or camera, or when sizes
  // disagree. A box with nothing above the plane gives an empty mask.
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const override;

 private:
  BoxDepthOptions options_;
};

}  // namespace spatialpin

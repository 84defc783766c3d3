#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"
#include "spatialpin/render/rasterizer.h"

namespace spatialpin {

// The observations of one object cut to its region of interest and resampled
// to at most `max_side` pixels, with the camera of that sub-image. Rendering
// the posed mesh into this camera compares like with like at a fraction of
// the full image's cost.
struct RoiView {
  PinholeCamera camera;   // camera of the ROI image
  cv::Mat shape_mask;     // occlusion-free mask (CV_8U 0/255)
  cv::Mat visible_mask;   // pixels where the object itself is seen (CV_8U 0/255)
  cv::Mat depth_m;        // CV_32F, 0 = invalid; empty when there is no depth
  int shape_pixels = 0;
};

// `visible` may be empty (then the shape mask stands in for it); `depth_m`
// may be empty. The ROI is the shape mask's bounding box grown by `margin`
// of its size on each side.
RoiView MakeRoiView(const PinholeCamera& camera, const cv::Mat& shape_mask, const cv::Mat& visible, const cv::Mat& depth_m,
                    int max_side, double margin = 0.25);

struct RoiRender {
  cv::Mat mask;
  cv::Mat depth;
};

// `mesh` is prepared once per object: closed meshes skip back faces.
RoiRender RenderInRoi(const RoiView& roi, const MaskMesh& mesh, const Sim3& camera_from_object, bool with_depth);

double MaskIou(const cv::Mat& a, const cv::Mat& b);

// Median of (observed - rendered) depth over pixels both see, restricted to
// visible object pixels; nullopt when fewer than `min_pixels` overlap.
// Residuals beyond `clip_m` are dropped: occluders and mixed pixels.
std::optional<double> MedianDepthOffset(const RoiView& roi, const RoiRender& render, double clip_m, int min_pixels = 10);

}  // namespace spatialpin

#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/models/inpainter.h"
#include "spatialpin/models/segmenter.h"

namespace spatialpin {

// The paper's two-step occlusion-free segmentation (Eq. 1): segment each
// object (occluded mask), inpaint every *other* object away, segment the
// object again in the inpainted image with the same prompt.

struct ObjectPrompt {
  int id = 0;
  std::string description;
  std::optional<cv::Rect> box;
};

struct TwoStepInput {
  cv::Mat bgr;                          // CV_8UC3
  cv::Mat depth_m;                      // CV_32F metres, 0 = invalid; may be empty (RGB-only)
  std::optional<PinholeCamera> camera;  // needed with depth
  std::vector<ObjectPrompt> objects;
};

struct TwoStepOptions {
  // The other objects' masks grow by this radius before inpainting so no
  // fragment of their silhouettes survives.
  int dilate_px = 5;
  // Support plane fit (camera frame) on the depth pixels outside all boxes.
  PlaneFitOptions plane_fit;
};

struct ObjectSegmentation {
  int id = 0;
  cv::Mat occluded_mask;        // step 1, CV_8U 0/255
  cv::Mat inpaint_mask;         // the other objects, dilated, minus this object's own pixels
  cv::Mat inpainted_bgr;        // the image with the other objects removed
  cv::Mat inpainted_depth_m;    // the depth with the other objects removed (empty without depth)
  cv::Rect second_box;          // prompt box of step 2: the box grown over the removed region it touches
  cv::Mat occlusion_free_mask;  // step 2 (united with the occluded mask)
  // Why step 1 found no mask (the segmenter's or detector's error); the
  // object's masks are then empty and the others go on without it. A step-2
  // failure keeps the step-1 mask as the occlusion-free one.
  std::string error;
};

struct TwoStepResult {
  std::vector<ObjectSegmentation> objects;  // in input order
  std::optional<Plane> support_plane;       // camera frame, when depth was given
  cv::Mat background_mask;                  // all objects, dilated
  cv::Mat background_bgr;                   // every object removed and inpainted
  cv::Mat background_depth_m;               // removed region filled by the support plane (empty without depth)
};

// Depth inpainting. The classical inpainters are image-only, so depth is
// filled geometrically:
//  - PlaneFillDepth: each masked pixel takes the depth where its ray meets
//    the support plane — what lies behind removed objects is the table or
//    floor. It is 0 (unknown) when the ray misses the plane or meets it
//    beyond the farthest surface seen around the hole (above the 90th
//    percentile of the depths in a 5 px ring, plus 5 %; holes within 10 px
//    of each other share one ring): a wall stands there, at a depth nobody
//    saw. Used for the background depth and each object's second step.
//  - ContinueObjectDepth: in the region an object's occluders covered, the
//    object's silhouette is continued (its 0/1 indicator inpainted by
//    Navier–Stokes, > 0.5 inside, and within the convex hull of its visible
//    part, as objects are nearly convex) and those pixels take the depth of the
//    nearest visible object pixel; the rest keeps `depth_m` (plane-filled by
//    the caller). Used for each object's second step: a plane fill alone
//    would cut the object at its occluder's edge.
cv::Mat PlaneFillDepth(const cv::Mat& depth_m, const cv::Mat& mask, const PinholeCamera& camera, const Plane& plane);
cv::Mat ContinueObjectDepth(const cv::Mat& depth_m, const cv::Mat& mask, const cv::Mat& object_mask);

// Runs Eq. 1 for every object. With depth, the support plane is fitted once
// and given to the segmenter in both steps. An other object is an occluder
// of this one when it touches it and is nearer there (any neighbour without
// depth). Step 2's box is the object's box grown over the connected parts of
// its occluders' removed region that touch its occluded mask (a box prompt cannot know the hidden extent otherwise; a
// description-prompted model would find it by itself). Throws
// spatialpin::Error for inconsistent input or a failing backend.
TwoStepResult SegmentOcclusionFree(const TwoStepInput& input, const Segmenter& segmenter, const Inpainter& inpainter,
                                   const TwoStepOptions& options = {});

// Writes every intermediate step as PNG into `dir` (created):
//   occluded/obj_<id>.png, inpaint_masks/obj_<id>.png, inpainted/obj_<id>.png,
//   inpainted_depth/obj_<id>.png (16-bit mm), occlusion_free/obj_<id>.png,
//   background_mask.png, background.png, background_depth.png (16-bit mm).
void WriteTwoStepOutputs(const TwoStepResult& result, const std::filesystem::path& dir);

}  // namespace spatialpin

#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/models/backends/rgbd_segmenter.h"
#include "spatialpin/scene/frame.h"

namespace spatialpin {

struct ProposalOptions {
  RgbdOptions rgbd;                   // support plane, flat clutter, depth edges
  double min_area_fraction = 0.0008;  // of the image: smaller regions are specks
  double min_top_m = 0.03;            // an object rises at least this high above the plane
  // It stands on the plane: its lowest points are within max(base_m,
  // base_rel × depth) of it (its foot may be hidden behind something nearer).
  // Its lowest points are its base_pixels lowest (2 % when it has fewer than
  // 50 × base_pixels): legs are a small share of a bed's or a dresser's pixels.
  double base_m = 0.06;
  double base_rel = 0.03;
  std::size_t base_pixels = 50;
  // A large plane facing up above the floor, within this of parallel to it,
  // is a shelf: what stands on it is an object of its own (a point under it
  // by more than the plane's band, rgbd.min_height_*, is not on it).
  double shelf_max_tilt_rad = 0.17;
  double max_extent_m = 3.0;  // wider or taller is the room (a wall), not an object
  double box_margin = 0.075;  // each side of a region's box, as a fraction of its size, before segmenting it
};

struct ObjectProposal {
  cv::Rect box;        // the region's box with a margin: the prompt its mask came from
  cv::Mat mask;        // CV_8U 0/255, the image's size
  double top_m = 0;    // highest point above the plane
};

// Objects found without boxes on an RGB-D frame: the depth-connected regions
// standing on the floor (the lowest large plane facing up) or on a shelf
// (another one above it: a table's top, a bed's), numbered left to right by
// their box. Throws spatialpin::Error when the depth and camera
// disagree with the image or no plane fits.
std::vector<ObjectProposal> ProposeObjects(const cv::Mat& bgr, const cv::Mat& depth_m, const PinholeCamera& camera,
                                           const ProposalOptions& options = {});

// The set-of-marks image: each mask outlined and its number (its index)
// written in a dark-backed label at the point deepest inside it.
cv::Mat DrawNumberedMarks(const cv::Mat& bgr, const std::vector<cv::Mat>& masks);

// True when the frame needs its objects found: depth and a camera, no masks
// and no object with a box (none listed, or names alone), and no detector.
bool NeedsObjectProposals(const Frame& frame, bool has_detector);

// The frame's objects become the proposals: id i, names[i] (else "object i"),
// the description kept from a listed object of that name, and the box. The
// masks are left to the frame's segmenter (the same rgbd segmentation from
// the same boxes by default, and with it the two-step occlusion-free masks).
void AdoptProposals(Frame& frame, const std::vector<ObjectProposal>& proposals, const std::vector<std::string>& names);

}  // namespace spatialpin

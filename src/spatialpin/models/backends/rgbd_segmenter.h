#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/models/segmenter.h"

namespace spatialpin {

struct RgbdOptions {
  // Points closer than max(min_height_m, min_height_rel × depth) to the
  // support plane belong to it (the sensor's noise grows with depth).
  double min_height_m = 0.008;
  double min_height_rel = 0.006;
  // Flat clutter (a board, a magazine): lower than this above the plane and
  // facing up within flat_max_tilt_rad is background, not an object.
  double flat_height_m = 0.03;
  double flat_max_tilt_rad = 0.5;
  int normal_step_px = 3;  // normals from the points this many pixels apart
  // Neighbouring pixels are one surface when their depths differ by less than
  // max(step_abs_m, step_rel × depth): an occluder's silhouette is a jump.
  double step_abs_m = 0.012;
  double step_rel = 0.02;
  // Along the surface, a full colour change counts as this much distance
  // when contested pixels are shared out (objects differ in colour).
  double colour_step_m = 0.02;
  int min_component_px = 30;   // smaller depth islands are noise
  // A box's further pieces may lie this many box widths (in metres at the
  // first piece's depth) in front of or behind the first piece.
  double piece_depth_per_width = 0.5;
  // Further back, a piece joins only where it comes this close to the
  // pieces taken (it follows on from them, as a bed's pillows and headboard
  // do from its mattress).
  int piece_touch_px = 3;
  double coincide_iou = 0.9;   // boxes overlapping this much cannot be told apart
  int close_radius_px = 2;     // closing of each mask (depth holes at edges)
  // Within this many pixels of the depth mask's edge, colour (GrabCut)
  // decides where the object ends (0 = depth alone).
  int refine_band_px = 8;
  // The depth mask shrunk by the depth-to-colour registration error (a few
  // pixels on Kinect-class sensors) is surely the object; colour may move
  // the rest of its edge.
  int sure_core_px = 3;
  // Walls: up to max_walls planes within wall_max_tilt_rad of vertical, each
  // holding wall_min_fraction of the frame's points within wall_band_m, with
  // at most wall_max_behind_fraction of them over wall_behind_m behind it.
  int max_walls = 6;
  double wall_max_tilt_rad = 0.26;
  double wall_min_fraction = 0.05;
  double wall_band_m = 0.04;
  double wall_behind_m = 0.15;
  double wall_max_behind_fraction = 0.05;
  PlaneFitOptions plane_fit;   // for the support plane when none is given
  int plane_stride_px = 4;
};

// What one RGB-D frame shows above its support plane, per pixel.
struct SupportAnalysis {
  Plane plane;          // camera frame, normal toward the camera
  cv::Mat points;       // CV_32FC3 camera points; z = 0 where depth is invalid
  cv::Mat height;       // CV_32F metres above the plane; 0 where invalid
  cv::Mat foreground;   // CV_8U 255: stands above the plane and is not flat clutter
  cv::Mat labels;       // CV_32S depth-connected components of the foreground, 1..n (0 none)
  std::vector<Plane> shelves;  // surfaces above the plane that things stand on too (camera frame)
  int components = 0;
  double fx_px = 0;     // the camera's focal length: a box's width in metres at a depth
};

// Back-projects the depth, fits the support plane when `plane` is absent
// (RANSAC on the pixels outside `exclude`), and labels what stands on it.
// A shelf (a table's or a bed's top above the floor) holds things like the
// plane: what lies flat on it is not foreground, and what stands on it is
// not connected to its surface, so it is a region of its own; the surface
// stays with what holds it up.
// Throws spatialpin::Error when sizes disagree or no plane fits.
SupportAnalysis AnalyzeSupport(const cv::Mat& depth_m, const PinholeCamera& camera,
                               const std::optional<Plane>& plane, const std::vector<cv::Rect>& exclude,
                               const RgbdOptions& options = {}, const std::vector<Plane>& shelves = {});

struct BoxPrompt {
  int id = 0;
  cv::Rect box;
};
struct JointMasks {
  std::vector<cv::Mat> masks;        // per prompt, CV_8U 0/255 (empty where it failed)
  std::vector<std::string> errors;   // per prompt, why it failed ("" = ok)
};

// Segments every box at once. Within each box the object is the set of
// depth-connected components above the plane that fills the box best and
// ends inside the boxes (a neighbour entering a loose box is cut by its edge
// and continues beyond); a pixel claimed by several boxes goes to the object
// whose own (uncontested) surface it is nearest to along the surface in 3D.
// A box inside another box has no pixel of its own: its object starts from
// all its candidate pieces but the other objects' first pieces, and when its
// best piece is the outer box's best piece (the outer object in front of
// it), its object is its best piece behind that one.
// A box that misses the image, coincides with an earlier box, or holds no
// valid depth or nothing above the plane fails alone with that reason.
JointMasks SegmentBoxesJointly(const cv::Mat& bgr, const SupportAnalysis& support, const std::vector<BoxPrompt>& boxes,
                               const RgbdOptions& options = {});

// The `rgbd` backend: SegmentBoxesJointly over the prompt's box and the other
// objects' boxes, returning the prompted object's mask. Throws
// spatialpin::Error (naming the object and the reason) without a box, depth
// or camera, or when the object fails.
class RgbdSegmenter : public Segmenter {
 public:
  explicit RgbdSegmenter(RgbdOptions options = {});
  std::string Name() const override { return "rgbd"; }
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const override;

 private:
  RgbdOptions options_;
};

}  // namespace spatialpin

#include "spatialpin/scene/two_step_segmentation.h"

#include <algorithm>
#include <limits>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "spatialpin/image/image_io.h"
#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// The surroundings of a depth hole: a ring this wide, its far quantile and a
// margin for the sensor's noise at that depth.
constexpr int kRingPx = 5;
constexpr double kRingFarQuantile = 0.9;
constexpr float kRingMargin = 0.05f;

// Depth where the ray through (u, v) meets the plane, 0 when it misses.
float PlaneDepth(const PinholeCamera& camera, const Plane& plane, int u, int v) {
  const Eigen::Vector3d ray = camera.BackProject({double(u), double(v)}, 1.0);  // z = 1
  const double denom = plane.normal.dot(ray);
  if (std::abs(denom) < 1e-12) return 0.0f;
  const double z = -plane.offset / denom;
  return z > 0 ? float(z) : 0.0f;
}

cv::Mat Dilated(const cv::Mat& mask, int radius_px) {
  if (radius_px <= 0) return mask.clone();
  const int k = 2 * radius_px + 1;
  cv::Mat out;
  cv::dilate(mask, out, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  return out;
}

// `box` grown over the connected regions of `removed` that touch `object`.
cv::Rect GrowOverRemoved(const cv::Rect& box, const cv::Mat& object, const cv::Mat& removed) {
  cv::Mat labels;
  const int n = cv::connectedComponents(removed, labels, 8, CV_32S);
  const cv::Mat touch = Dilated(object, 1);
  std::vector<bool> adjacent(n, false);
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      const int l = labels.at<int>(v, u);
      if (l > 0 && touch.at<uchar>(v, u)) adjacent[l] = true;
    }
  }
  cv::Rect grown = box;
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      if (adjacent[labels.at<int>(v, u)] && labels.at<int>(v, u) > 0) grown |= cv::Rect(u, v, 1, 1);
    }
  }
  return grown;
}

// Mean valid depth over a mask, 0 when it has none.
double MeanDepth(const cv::Mat& depth_m, const cv::Mat& mask) {
  const cv::Mat valid = mask & (depth_m > 0);
  return cv::countNonZero(valid) > 0 ? cv::mean(depth_m, valid)[0] : 0.0;
}

// Whether `other` is in front of `object` where they meet (so it may hide
// part of it). Without depth any neighbour may.
bool Occludes(const cv::Mat& other, const cv::Mat& object, const cv::Mat& depth_m) {
  const cv::Mat other_rim = Dilated(object, 2) & other, object_rim = Dilated(other, 2) & object;
  if (cv::countNonZero(other_rim) == 0) return false;
  if (depth_m.empty()) return true;
  const double z_other = MeanDepth(depth_m, other_rim), z_object = MeanDepth(depth_m, object_rim);
  return z_other > 0 && z_object > 0 && z_other < z_object;
}

void CheckInput(const TwoStepInput& input) {
  if (input.bgr.empty() || input.bgr.type() != CV_8UC3) throw Error("two-step segmentation: image must be 8-bit BGR");
  if (!input.depth_m.empty()) {
    if (input.depth_m.type() != CV_32FC1 || input.depth_m.size() != input.bgr.size()) {
      throw Error("two-step segmentation: depth must be CV_32F of the image's size");
    }
    if (!input.camera) throw Error("two-step segmentation: depth given without a camera");
  }
  if (input.objects.empty()) throw Error("two-step segmentation: no objects to segment");
}

}  // namespace

cv::Mat PlaneFillDepth(const cv::Mat& depth_m, const cv::Mat& mask, const PinholeCamera& camera, const Plane& plane) {
  cv::Mat out = depth_m.clone();
  // In a room the floor ends at the walls: where its ray runs on beyond the
  // farthest surface seen around the hole, something nearer (a wall) hides
  // it, and which depth that has is unknown.
  // Holes this close share their surroundings: one component of the
  // dilated mask holds a hole and its ring.
  cv::Mat holes;
  const cv::Mat grown = Dilated(mask, kRingPx);
  const int n = cv::connectedComponents(grown, holes, 8, CV_32S);
  std::vector<std::vector<float>> ring(n);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const float z = depth_m.at<float>(v, u);
      if (grown.at<uchar>(v, u) && !mask.at<uchar>(v, u) && z > 0) ring[holes.at<int>(v, u)].push_back(z);
    }
  std::vector<float> farthest(n, 0.0f);
  for (int k = 1; k < n; ++k) {
    if (ring[k].empty()) continue;
    const auto q = ring[k].begin() + std::ptrdiff_t(kRingFarQuantile * (ring[k].size() - 1));
    std::nth_element(ring[k].begin(), q, ring[k].end());
    farthest[k] = *q * (1.0f + kRingMargin);
  }
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      if (!mask.at<uchar>(v, u)) continue;
      const float z = PlaneDepth(camera, plane, u, v);
      const float limit = farthest[holes.at<int>(v, u)];
      out.at<float>(v, u) = limit > 0 && z > limit ? 0.0f : z;
    }
  }
  return out;
}

cv::Mat ContinueObjectDepth(const cv::Mat& depth_m, const cv::Mat& mask, const cv::Mat& object_mask) {
  cv::Mat out = depth_m.clone();
  if (cv::countNonZero(object_mask) == 0) return out;
  // Shape continuation: the object's indicator, inpainted, continues its
  // silhouette's edges through the hole.
  cv::Mat indicator, continued;
  object_mask.convertTo(indicator, CV_32F, 1.0 / 255.0);
  cv::inpaint(indicator, mask, continued, 5.0, cv::INPAINT_NS);  // Telea overshoots on float images
  // Objects are (nearly) convex: the continuation stays in the visible
  // part's convex hull.
  std::vector<cv::Point> points, hull;
  cv::findNonZero(object_mask, points);
  cv::convexHull(points, hull);
  cv::Mat inside_hull = cv::Mat::zeros(object_mask.size(), CV_8UC1);
  cv::fillConvexPoly(inside_hull, hull, cv::Scalar(255));
  // Depth of the nearest visible object pixel.
  cv::Mat distance, labels;
  cv::distanceTransform(~object_mask, distance, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<float> label_depth(object_mask.total() + 1, 0.0f);
  for (int v = 0; v < object_mask.rows; ++v) {
    for (int u = 0; u < object_mask.cols; ++u) {
      if (object_mask.at<uchar>(v, u)) label_depth[labels.at<int>(v, u)] = depth_m.at<float>(v, u);
    }
  }
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      if (!mask.at<uchar>(v, u) || !inside_hull.at<uchar>(v, u) || continued.at<float>(v, u) <= 0.5f) continue;
      const float z = label_depth[labels.at<int>(v, u)];
      if (z > 0) out.at<float>(v, u) = z;
    }
  }
  return out;
}

TwoStepResult SegmentOcclusionFree(const TwoStepInput& input, const Segmenter& segmenter, const Inpainter& inpainter,
                                   const TwoStepOptions& options) {
  CheckInput(input);
  TwoStepResult result;
  const bool has_depth = !input.depth_m.empty();
  if (has_depth) {
    std::vector<cv::Rect> boxes;
    for (const ObjectPrompt& o : input.objects) {
      if (o.box) boxes.push_back(*o.box);
    }
    result.support_plane = FitSupportPlane(input.depth_m, *input.camera, boxes, options.plane_fit);
  }
  auto prompt_for = [&](const ObjectPrompt& o, const cv::Mat& depth, const std::optional<cv::Rect>& box) {
    SegmentPrompt p;
    p.object_id = o.id;
    p.description = o.description;
    p.box = box;
    p.depth_m = depth;
    p.camera = input.camera;
    p.support_plane = result.support_plane;
    return p;
  };

  // Step 1: every object as it is seen.
  for (const ObjectPrompt& o : input.objects) {
    ObjectSegmentation s;
    s.id = o.id;
    try {
      SegmentPrompt prompt = prompt_for(o, input.depth_m, o.box);
      // Step 1 sees every object, so contested pixels can be shared out.
      for (const ObjectPrompt& other : input.objects)
        if (&other != &o && other.box) prompt.other_boxes.emplace_back(other.id, *other.box);
      s.occluded_mask = segmenter.Segment(input.bgr, prompt);
      if (s.occluded_mask.size() != input.bgr.size() || s.occluded_mask.type() != CV_8UC1) {
        throw Error(fmt::format("two-step segmentation: {} returned a mask of the wrong size or type for object {}",
                                segmenter.Name(), o.id));
      }
    } catch (const Error& e) {
      s.error = e.what();
      s.occluded_mask = cv::Mat::zeros(input.bgr.size(), CV_8UC1);
    }
    result.objects.push_back(std::move(s));
  }

  // Step 2: remove the others, segment again.
  for (std::size_t i = 0; i < input.objects.size(); ++i) {
    const ObjectPrompt& o = input.objects[i];
    ObjectSegmentation& s = result.objects[i];
    cv::Mat others = cv::Mat::zeros(input.bgr.size(), CV_8UC1);
    cv::Mat occluders = others.clone();
    for (std::size_t j = 0; j < input.objects.size(); ++j) {
      if (j == i) continue;
      const cv::Mat& mj = result.objects[j].occluded_mask;
      others |= mj;
      if (Occludes(mj, s.occluded_mask, input.depth_m)) occluders |= mj;
    }
    // The dilation must not erase the object being re-segmented.
    s.inpaint_mask = Dilated(others, options.dilate_px) & ~s.occluded_mask;
    occluders = Dilated(occluders, options.dilate_px) & ~s.occluded_mask;
    s.inpainted_bgr = inpainter.Inpaint(input.bgr, s.inpaint_mask);
    if (has_depth) {
      // Behind the removed objects is the table, except where they stood in
      // front of this object: there its shape and depth continue.
      const cv::Mat behind = PlaneFillDepth(input.depth_m, s.inpaint_mask, *input.camera, *result.support_plane);
      s.inpainted_depth_m = ContinueObjectDepth(behind, occluders, s.occluded_mask);
    }
    std::optional<cv::Rect> box = o.box;
    if (box) {
      s.second_box = GrowOverRemoved(*box, s.occluded_mask, occluders) & cv::Rect(0, 0, input.bgr.cols, input.bgr.rows);
      box = s.second_box;
    }
    if (!s.error.empty()) {
      s.occlusion_free_mask = s.occluded_mask.clone();
      continue;
    }
    try {
      s.occlusion_free_mask =
          segmenter.Segment(s.inpainted_bgr, prompt_for(o, s.inpainted_depth_m, box)) | s.occluded_mask;
    } catch (const Error&) {
      s.occlusion_free_mask = s.occluded_mask.clone();
    }
  }

  // Background: every object removed.
  result.background_mask = cv::Mat::zeros(input.bgr.size(), CV_8UC1);
  for (const ObjectSegmentation& s : result.objects) result.background_mask |= s.occluded_mask;
  result.background_mask = Dilated(result.background_mask, options.dilate_px);
  result.background_bgr = inpainter.Inpaint(input.bgr, result.background_mask);
  if (has_depth) {
    result.background_depth_m =
        PlaneFillDepth(input.depth_m, result.background_mask, *input.camera, *result.support_plane);
  }
  return result;
}

namespace {

// Millimetre PNGs for viewing. The filled floor is where a ray meets the
// support plane, kilometres away near the horizon: beyond the 16-bit range
// (65.535 m) it is written as no depth rather than failing the scene.
void WriteViewDepth(const std::filesystem::path& path, const cv::Mat& depth_m) {
  constexpr double kScaleM = 0.001;
  cv::Mat in_range = depth_m.clone();
  in_range.setTo(0.0f, depth_m > float(std::numeric_limits<uint16_t>::max() * kScaleM));
  WriteDepthPng16(path, in_range, kScaleM);
}

}  // namespace

void WriteTwoStepOutputs(const TwoStepResult& result, const std::filesystem::path& dir) {
  for (const char* sub : {"occluded", "inpaint_masks", "inpainted", "inpainted_depth", "occlusion_free"}) {
    std::filesystem::create_directories(dir / sub);
  }
  for (const ObjectSegmentation& s : result.objects) {
    const std::string name = fmt::format("obj_{}.png", s.id);
    WriteMask(dir / "occluded" / name, s.occluded_mask);
    WriteMask(dir / "inpaint_masks" / name, s.inpaint_mask);
    WriteRgb(dir / "inpainted" / name, s.inpainted_bgr);
    if (!s.inpainted_depth_m.empty()) WriteViewDepth(dir / "inpainted_depth" / name, s.inpainted_depth_m);
    WriteMask(dir / "occlusion_free" / name, s.occlusion_free_mask);
  }
  WriteMask(dir / "background_mask.png", result.background_mask);
  WriteRgb(dir / "background.png", result.background_bgr);
  if (!result.background_depth_m.empty()) {
    WriteViewDepth(dir / "background_depth.png", result.background_depth_m);
  }
}

}  // namespace spatialpin

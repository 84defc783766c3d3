#include "spatialpin/scene/object_proposals.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/plane_fit.h"
#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

namespace {

// The floor is the lowest large plane facing up; the others above it,
// parallel to it (a table's top, a bed's), are shelves things stand on too.
// Without one facing up, the largest plane (a table seen from straight above).
std::pair<Plane, std::vector<Plane>> FloorAndShelves(const cv::Mat& depth_m, const PinholeCamera& camera,
                                                     const ProposalOptions& o) {
  const std::vector<Eigen::Vector3d> points = PlaneFitPoints(depth_m, camera, {}, o.rgbd.plane_stride_px);
  if (points.size() < 3) throw Error("object proposals: fewer than 3 valid depth pixels");
  const std::vector<PlaneFit> planes = FitLargePlanes(points, o.rgbd.plane_fit);
  std::vector<Plane> up;
  for (const PlaneFit& f : planes)
    if (FacesUpInImage(f.plane.normal)) up.push_back(f.plane);
  if (up.empty()) return {planes.front().plane, {}};
  // Normals face the camera: the offset is the camera's height above each.
  std::sort(up.begin(), up.end(), [](const Plane& a, const Plane& b) { return a.offset > b.offset; });
  std::vector<Plane> shelves;
  for (std::size_t i = 1; i < up.size(); ++i)
    if (up[i].normal.dot(up.front().normal) >= std::cos(o.shelf_max_tilt_rad)) shelves.push_back(up[i]);
  return {up.front(), shelves};
}

}  // namespace

std::vector<ObjectProposal> ProposeObjects(const cv::Mat& bgr, const cv::Mat& depth_m, const PinholeCamera& camera,
                                           const ProposalOptions& o) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("object proposals: image must be 8-bit BGR");
  if (depth_m.size() != bgr.size()) throw Error("object proposals: depth must have the image's size");
  const auto [floor, shelves] = FloorAndShelves(depth_m, camera, o);
  const SupportAnalysis s = AnalyzeSupport(depth_m, camera, floor, {}, o.rgbd, shelves);
  struct Stats {
    int area = 0;
    std::vector<float> heights;  // above the floor
    std::vector<float> rests;    // above the surface under it: the floor or a shelf
    cv::Vec3f lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
    double depth_sum = 0;
  };
  std::vector<Stats> stats(s.components + 1);
  for (int v = 0; v < s.labels.rows; ++v)
    for (int u = 0; u < s.labels.cols; ++u) {
      const int l = s.labels.at<int>(v, u);
      if (!l) continue;
      Stats& st = stats[l];
      ++st.area;
      const float height = s.height.at<float>(v, u);
      st.heights.push_back(height);
      const cv::Vec3f& p = s.points.at<cv::Vec3f>(v, u);
      float rest = height;
      for (const Plane& shelf : s.shelves) {
        const double above = shelf.SignedDistance({p[0], p[1], p[2]});
        if (above > -std::max(o.rgbd.min_height_m, o.rgbd.min_height_rel * p[2]))
          rest = std::min(rest, float(std::max(0.0, above)));
      }
      st.rests.push_back(rest);
      for (int k = 0; k < 3; ++k) st.lo[k] = std::min(st.lo[k], p[k]), st.hi[k] = std::max(st.hi[k], p[k]);
      st.depth_sum += p[2];
    }
  const int min_area = std::max(o.rgbd.min_component_px, int(o.min_area_fraction * bgr.total()));
  std::vector<ObjectProposal> out;
  for (int l = 1; l <= s.components; ++l) {
    Stats& st = stats[l];
    if (st.area < min_area) continue;
    std::sort(st.heights.begin(), st.heights.end());
    std::sort(st.rests.begin(), st.rests.end());
    const double base = st.rests[std::min<std::size_t>(st.rests.size() / 50, o.base_pixels)], top = st.heights[st.heights.size() - 1 - st.heights.size() / 100];
    const double depth = st.depth_sum / st.area;
    if (top < o.min_top_m || base > std::max(o.base_m, o.base_rel * depth)) continue;
    if (cv::norm(st.hi - st.lo) > o.max_extent_m * std::sqrt(2.0)) continue;
    ObjectProposal p;
    p.box = cv::boundingRect(s.labels == l);
    p.top_m = top;
    out.push_back(std::move(p));
  }
  // Each region's box, grown by a margin, is segmented jointly with the
  // others as if a user had drawn it: its edge then follows colour where the
  // depth has holes or shadows, and a region split by a hole is rejoined.
  std::vector<BoxPrompt> prompts;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const cv::Rect& b = out[i].box;
    const int dx = int(std::lround(o.box_margin * b.width)), dy = int(std::lround(o.box_margin * b.height));
    prompts.push_back({int(i), cv::Rect(b.x - dx, b.y - dy, b.width + 2 * dx, b.height + 2 * dy) &
                                   cv::Rect(0, 0, bgr.cols, bgr.rows)});
  }
  const JointMasks joint = SegmentBoxesJointly(bgr, s, prompts, o.rgbd);
  std::vector<ObjectProposal> segmented;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!joint.errors[i].empty() || cv::countNonZero(joint.masks[i]) < min_area) continue;
    out[i].mask = joint.masks[i];
    out[i].box = prompts[i].box;
    segmented.push_back(std::move(out[i]));
  }
  out = std::move(segmented);
  std::stable_sort(out.begin(), out.end(), [](const ObjectProposal& a, const ObjectProposal& b) {
    return a.box.x + a.box.width / 2 < b.box.x + b.box.width / 2;
  });
  return out;
}

cv::Mat DrawNumberedMarks(const cv::Mat& bgr, const std::vector<cv::Mat>& masks) {
  cv::Mat out = bgr.clone();
  const double scale = std::max(0.5, bgr.rows / 600.0);
  const int thick = std::max(1, int(std::lround(2 * scale)));
  for (std::size_t i = 0; i < masks.size(); ++i) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(masks[i].clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out, contours, -1, cv::Scalar(0, 255, 255), thick);
  }
  // Numbers after every outline, so no outline crosses a number.
  for (std::size_t i = 0; i < masks.size(); ++i) {
    cv::Mat inside;
    cv::Mat padded;
    cv::copyMakeBorder(masks[i], padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::distanceTransform(padded, inside, cv::DIST_L2, 5);
    cv::Point at;
    cv::minMaxLoc(inside, nullptr, nullptr, nullptr, &at);
    at -= cv::Point(1, 1);
    const std::string text = std::to_string(i);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &baseline);
    const cv::Point origin(std::clamp(at.x - size.width / 2, 0, std::max(0, out.cols - size.width)),
                           std::clamp(at.y + size.height / 2, size.height, out.rows - 1));
    cv::rectangle(out, origin + cv::Point(-3, baseline), origin + cv::Point(size.width + 3, -size.height - 3),
                  cv::Scalar(0, 0, 0), cv::FILLED);
    cv::putText(out, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), thick, cv::LINE_AA);
  }
  return out;
}

bool NeedsObjectProposals(const Frame& frame, bool has_detector) {
  if (has_detector || frame.depth_m.empty() || !frame.camera || !frame.masks.empty()) return false;
  return std::none_of(frame.objects.begin(), frame.objects.end(), [](const FrameObject& f) { return f.box.has_value(); });
}

void AdoptProposals(Frame& frame, const std::vector<ObjectProposal>& proposals, const std::vector<std::string>& names) {
  std::vector<FrameObject> listed = std::move(frame.objects);
  frame.objects.clear();
  frame.masks.clear();
  frame.amodal_masks.clear();
  for (std::size_t i = 0; i < proposals.size(); ++i) {
    FrameObject f;
    f.id = int(i);
    f.name = i < names.size() && !names[i].empty() ? names[i] : fmt::format("object {}", i);
    for (const FrameObject& l : listed)
      if (l.name == f.name) f.description = l.description;
    f.box = proposals[i].box;
    frame.objects.push_back(f);
  }
}

}  // namespace spatialpin

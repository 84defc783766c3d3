#include "spatialpin/models/backends/rgbd_segmenter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <queue>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

double BoxIoU(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::string RectText(const cv::Rect& r) { return fmt::format("[{}, {}, {}, {}]", r.x, r.y, r.width, r.height); }

const cv::Point kNeighbours[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};

double StepTolerance(const RgbdOptions& o, double z) { return std::max(o.step_abs_m, o.step_rel * z); }

// One component's share of one box.
struct Part {
  int label = 0;
  int in_box = 0;
  cv::Rect bounds;  // of its pixels in the box
  std::vector<float> depths;
  double score = 0;
  float Quantile(double q) const { return depths[std::min(depths.size() - 1, std::size_t(q * depths.size()))]; }
};

// The depth edge sits a few pixels off the colour edge (the depth sensor
// sees from beside the colour camera, mixes edge pixels, and misses the
// object's foot on the plane). In a band around the depth mask, GrabCut's
// colour models decide; the core stays the object, the rest of the box,
// the other objects and what lies beyond the band stay out.
cv::Mat RefineEdge(const cv::Mat& bgr, const SupportAnalysis& s, const std::vector<cv::Mat>& masks, std::size_t i,
                   const cv::Rect& box, int band, int sure_core_px) {
  const cv::Mat& mask = masks[i];
  const cv::Rect roi = (box + cv::Size(2 * band, 2 * band) - cv::Point(band, band)) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  const auto disc = [](int r) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}); };
  cv::Mat core, reach;
  cv::erode(mask(roi), core, disc(sure_core_px));
  cv::dilate(mask(roi), reach, disc(band));
  cv::Mat labels(roi.size(), CV_8U, cv::Scalar(cv::GC_BGD));
  labels.setTo(cv::GC_PR_BGD, reach);
  // Where the sensor saw nothing (the projector's shadow beside a nearer
  // object, dark or glossy faces), only colour can tell: anywhere in the box.
  cv::Mat no_depth;
  cv::extractChannel(s.points(roi), no_depth, 2);
  no_depth = no_depth <= 0;
  labels.setTo(cv::GC_PR_BGD, no_depth);
  labels.setTo(cv::GC_PR_FGD, mask(roi));
  labels.setTo(cv::GC_FGD, core);
  cv::Mat outside_box(roi.size(), CV_8U, cv::Scalar(255));
  outside_box((box & roi) - roi.tl()).setTo(0);
  labels.setTo(cv::GC_BGD, outside_box);
  // Colour may add only what depth cannot place: pixels without depth and
  // those too low to stand out from the plane (the object's foot). A pixel
  // whose depth stands above the plane outside the depth mask is something
  // else, however alike its colour.
  const cv::Mat stands = s.foreground(roi) & ~mask(roi);
  labels.setTo(cv::GC_BGD, stands);
  for (std::size_t j = 0; j < masks.size(); ++j)
    if (j != i && !masks[j].empty()) labels.setTo(cv::GC_BGD, masks[j](roi));
  if (cv::countNonZero(labels == cv::GC_FGD) == 0 || cv::countNonZero(labels == cv::GC_BGD) == 0) return mask;
  cv::Mat bgd, fgd;
  cv::theRNG().state = 0x12345678u;  // grabCut's k-means draws from it
  cv::grabCut(bgr(roi), labels, cv::Rect(), bgd, fgd, 3, cv::GC_INIT_WITH_MASK);
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8U);
  out(roi).setTo(255, (labels & 1));
  // The refined object stays one piece: the part connected to its core.
  cv::Mat pieces;
  cv::connectedComponents(out, pieces, 4, CV_32S);
  std::vector<bool> keep(cv::countNonZero(out) + 1, false);
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u)
      if (core.at<uchar>(v, u)) keep[pieces.at<int>(v + roi.y, u + roi.x)] = true;
  for (int v = roi.y; v < roi.y + roi.height; ++v)
    for (int u = roi.x; u < roi.x + roi.width; ++u)
      if (out.at<uchar>(v, u) && !keep[pieces.at<int>(v, u)]) out.at<uchar>(v, u) = 0;
  return out;
}

// Where component `label` (within `bounds`) comes within `touch_px` of
// `taken`: the difference of the median depths on either side of the
// contact, or nothing when they do not touch.
std::optional<double> ContactStep(const SupportAnalysis& s, int label, const cv::Rect& bounds, const cv::Mat& taken,
                                  int touch_px) {
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * touch_px + 1, 2 * touch_px + 1});
  const cv::Rect roi = (bounds + cv::Size(4 * touch_px, 4 * touch_px) - cv::Point(2 * touch_px, 2 * touch_px)) &
                       cv::Rect(0, 0, taken.cols, taken.rows);
  const cv::Mat piece = s.labels(roi) == label;
  cv::Mat near_taken, near_piece;
  cv::dilate(taken(roi), near_taken, disc);
  cv::dilate(piece, near_piece, disc);
  std::vector<float> piece_z, taken_z;
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const float z = s.points.at<cv::Vec3f>(v + roi.y, u + roi.x)[2];
      if (piece.at<uchar>(v, u) && near_taken.at<uchar>(v, u)) piece_z.push_back(z);
      if (taken.at<uchar>(v + roi.y, u + roi.x) && near_piece.at<uchar>(v, u)) taken_z.push_back(z);
    }
  if (piece_z.empty() || taken_z.empty()) return std::nullopt;
  const auto median = [](std::vector<float>& z) {
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    return z[z.size() / 2];
  };
  return std::abs(median(piece_z) - median(taken_z));
}

// A room's walls stand on the floor like furniture, and what stands against
// them is depth-connected to them. A wall is a large vertical plane with
// (next to) nothing behind it, as the room ends there; a dresser's front is
// as large and as vertical, but the wall shows behind it.
void RemoveWalls(SupportAnalysis& s, const RgbdOptions& o) {
  const int stride = std::max(1, o.plane_stride_px);
  std::vector<Eigen::Vector3d> candidates, all;
  for (int v = 0; v < s.points.rows; v += stride)
    for (int u = 0; u < s.points.cols; u += stride) {
      const cv::Vec3f& q = s.points.at<cv::Vec3f>(v, u);
      if (q[2] <= 0) continue;
      all.emplace_back(q[0], q[1], q[2]);
      if (s.foreground.at<uchar>(v, u)) candidates.push_back(all.back());
    }
  const double sin_vertical = std::sin(o.wall_max_tilt_rad);
  for (int k = 0; k < o.max_walls; ++k) {
    if (candidates.size() < std::max<std::size_t>(3, std::size_t(o.wall_min_fraction * all.size()))) return;
    PlaneFitOptions fit = o.plane_fit;
    fit.threshold_m = o.wall_band_m;
    fit.orient_toward = Eigen::Vector3d::Zero();
    fit.min_inlier_fraction = 0;
    fit.seed = o.plane_fit.seed + 1 + k;
    PlaneFit wall;
    try {
      wall = FitPlaneRansac(candidates, fit);
    } catch (const Error&) {
      return;  // nothing plane-like is left
    }
    if (wall.inliers.size() < o.wall_min_fraction * all.size()) return;
    std::size_t behind = 0;
    for (const Eigen::Vector3d& p : all) behind += wall.plane.SignedDistance(p) < -o.wall_behind_m;
    const bool is_wall = std::abs(wall.plane.normal.dot(s.plane.normal)) <= sin_vertical &&
                         behind <= o.wall_max_behind_fraction * all.size();
    std::vector<Eigen::Vector3d> rest;
    for (const Eigen::Vector3d& p : candidates)
      if (std::abs(wall.plane.SignedDistance(p)) > o.wall_band_m) rest.push_back(p);
    candidates = std::move(rest);
    if (!is_wall) continue;  // a bed's top, a dresser's front: the search goes on below it
    for (int v = 0; v < s.points.rows; ++v)
      for (int u = 0; u < s.points.cols; ++u) {
        const cv::Vec3f& q = s.points.at<cv::Vec3f>(v, u);
        if (s.foreground.at<uchar>(v, u) && std::abs(wall.plane.SignedDistance({q[0], q[1], q[2]})) <= o.wall_band_m)
          s.foreground.at<uchar>(v, u) = 0;
      }
  }
}

}  // namespace

SupportAnalysis AnalyzeSupport(const cv::Mat& depth_m, const PinholeCamera& camera, const std::optional<Plane>& plane,
                               const std::vector<cv::Rect>& exclude, const RgbdOptions& o,
                               const std::vector<Plane>& shelves) {
  if (depth_m.type() != CV_32FC1 || depth_m.cols != camera.width || depth_m.rows != camera.height) {
    throw Error(fmt::format("rgbd: depth must be CV_32F of the camera's {}x{} size", camera.width, camera.height));
  }
  SupportAnalysis s;
  s.fx_px = camera.fx;
  s.plane = (plane ? *plane : FitSupportPlane(depth_m, camera, exclude, o.plane_fit, o.plane_stride_px))
                .OrientedToward(Eigen::Vector3d::Zero());
  for (const Plane& shelf : shelves) s.shelves.push_back(shelf.OrientedToward(Eigen::Vector3d::Zero()));
  const int w = depth_m.cols, h = depth_m.rows;
  s.points = cv::Mat(h, w, CV_32FC3, cv::Scalar::all(0));
  s.height = cv::Mat::zeros(h, w, CV_32F);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth_m.at<float>(v, u);
      if (!(z > 0) || !std::isfinite(z)) continue;
      const Eigen::Vector3d p = camera.BackProject({double(u), double(v)}, z);
      s.points.at<cv::Vec3f>(v, u) = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
      s.height.at<float>(v, u) = float(s.plane.SignedDistance(p));
    }
  auto point = [&](int u, int v) {
    const cv::Vec3f& q = s.points.at<cv::Vec3f>(v, u);
    return Eigen::Vector3d(q[0], q[1], q[2]);
  };
  // A surface faces up when its normal, from the points a few pixels apart,
  // is the plane's.
  const double cos_flat = std::cos(o.flat_max_tilt_rad);
  const int k = std::max(1, o.normal_step_px);
  auto normal_up = [&](int u, int v) {
    if (u < k || v < k || u + k >= w || v + k >= h) return false;
    for (const cv::Point d : {cv::Point(k, 0), cv::Point(-k, 0), cv::Point(0, k), cv::Point(0, -k)})
      if (!(depth_m.at<float>(v + d.y, u + d.x) > 0)) return false;
    const Eigen::Vector3d n = (point(u + k, v) - point(u - k, v)).cross(point(u, v + k) - point(u, v - k));
    return n.norm() > 0 && std::abs(n.normalized().dot(s.plane.normal)) > cos_flat;
  };
  // Flat clutter faces up, with those points on one surface. (A shelf seen
  // as obliquely as a far table top has neighbours a few pixels apart that
  // differ in depth by more than a step: there only the normal counts.)
  auto faces_up = [&](int u, int v) {
    if (!normal_up(u, v)) return false;
    const double z = depth_m.at<float>(v, u);
    const double tol = StepTolerance(o, z);
    for (const cv::Point d : {cv::Point(k, 0), cv::Point(-k, 0), cv::Point(0, k), cv::Point(0, -k)})
      if (std::abs(depth_m.at<float>(v + d.y, u + d.x) - z) > tol) return false;
    return true;
  };
  s.foreground = cv::Mat::zeros(h, w, CV_8U);
  // Which shelf's surface a pixel lies on (-1: none). What stands on a shelf
  // is not connected to it; the shelf stays with what holds it up.
  cv::Mat on_shelf(h, w, CV_8S, cv::Scalar(-1)), in_band(h, w, CV_8S, cv::Scalar(-1)), band_up = cv::Mat::zeros(h, w, CV_8U);
  auto above_shelf_of = [&](const cv::Point& surface, const cv::Point& q) {
    const int i = on_shelf.at<int8_t>(surface);
    if (i < 0 || on_shelf.at<int8_t>(q) >= 0) return false;
    const double z = depth_m.at<float>(q);
    return s.shelves[i].SignedDistance(point(q.x, q.y)) > std::max(o.min_height_m, o.min_height_rel * z);
  };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth_m.at<float>(v, u);
      if (!(z > 0) || !std::isfinite(z)) continue;
      const double tol = std::max(o.min_height_m, o.min_height_rel * z);
      auto flat_on = [&](double ht) { return ht > 0 && ht < o.flat_height_m && faces_up(u, v); };
      const float ht = s.height.at<float>(v, u);
      if (ht <= tol || flat_on(ht)) continue;
      bool clutter = false;
      for (std::size_t i = 0; i < s.shelves.size() && !clutter; ++i) {
        const double above = s.shelves[i].SignedDistance(point(u, v));
        if (std::abs(above) <= tol) {
          in_band.at<int8_t>(v, u) = int8_t(i);
          if (normal_up(u, v)) band_up.at<uchar>(v, u) = 255;
        }
        else clutter = flat_on(above);
      }
      if (!clutter) s.foreground.at<uchar>(v, u) = 255;
    }
  // A shelf's surface is each connected part of its band that mostly faces
  // up (with the rims where what stands on it meets it); the side of an
  // object that merely crosses the shelf's height is not on it.
  for (std::size_t i = 0; i < s.shelves.size(); ++i) {
    const cv::Mat band = in_band == int(i);
    cv::Mat parts, stats, centroids;
    const int n = cv::connectedComponentsWithStats(band, parts, stats, centroids, 4, CV_32S);
    std::vector<int> up(n, 0);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        if (band_up.at<uchar>(v, u)) ++up[parts.at<int>(v, u)];
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const int c = parts.at<int>(v, u);
        if (c > 0 && 2 * up[c] >= stats.at<int>(c, cv::CC_STAT_AREA)) on_shelf.at<int8_t>(v, u) = int8_t(i);
      }
  }
  RemoveWalls(s, o);
  // Depth-connected components of the foreground (4-neighbourhood).
  s.labels = cv::Mat::zeros(h, w, CV_32S);
  std::vector<cv::Point> members;
  int next = 0;
  for (int v0 = 0; v0 < h; ++v0)
    for (int u0 = 0; u0 < w; ++u0) {
      if (!s.foreground.at<uchar>(v0, u0) || s.labels.at<int>(v0, u0)) continue;
      const int label = ++next;
      members.assign(1, {u0, v0});
      s.labels.at<int>(v0, u0) = label;
      for (std::size_t i = 0; i < members.size(); ++i) {
        const cv::Point p = members[i];
        const float z = depth_m.at<float>(p);
        const double tol = StepTolerance(o, z);
        for (const cv::Point d : kNeighbours) {
          const cv::Point q = p + d;
          if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h) continue;
          if (!s.foreground.at<uchar>(q) || s.labels.at<int>(q)) continue;
          if (std::abs(depth_m.at<float>(q) - z) >= tol) continue;
          if (above_shelf_of(p, q) || above_shelf_of(q, p)) continue;
          s.labels.at<int>(q) = label;
          members.push_back(q);
        }
      }
      if (int(members.size()) < o.min_component_px) {
        for (const cv::Point& p : members) s.labels.at<int>(p) = -1;  // noise: visited, no component
        --next;
      }
    }
  s.labels.setTo(0, s.labels < 0);
  s.components = next;
  return s;
}

JointMasks SegmentBoxesJointly(const cv::Mat& bgr, const SupportAnalysis& s, const std::vector<BoxPrompt>& prompts,
                               const RgbdOptions& o) {
  const int w = s.labels.cols, h = s.labels.rows;
  const cv::Rect image(0, 0, w, h);
  const std::size_t n = prompts.size();
  JointMasks out;
  out.masks.assign(n, cv::Mat());
  out.errors.assign(n, "");
  std::vector<cv::Rect> box(n);
  for (std::size_t i = 0; i < n; ++i) {
    box[i] = prompts[i].box & image;
    if (prompts[i].box.width <= 0 || prompts[i].box.height <= 0 || box[i].area() == 0)
      out.errors[i] = fmt::format("its box {} lies outside the {}x{} image", RectText(prompts[i].box), w, h);
  }
  // Boxes that (nearly) coincide hold the same pixels: the object with the
  // higher id cannot be told from the other one and fails.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n && out.errors[i].empty(); ++j) {
      if (i == j || !out.errors[j].empty() || box[j].area() == 0) continue;
      const bool later = prompts[j].id < prompts[i].id || (prompts[j].id == prompts[i].id && j < i);
      const double iou = BoxIoU(box[i], box[j]);
      if (later && iou >= o.coincide_iou)
        out.errors[i] = fmt::format("its box {} coincides with object {}'s box {} (IoU {:.2f}): their pixels cannot "
                                    "be told apart",
                                    RectText(prompts[i].box), prompts[j].id, RectText(prompts[j].box), iou);
    }

  cv::Mat in_any = cv::Mat::zeros(h, w, CV_8U);
  for (std::size_t i = 0; i < n; ++i)
    if (out.errors[i].empty()) in_any(box[i]).setTo(255);
  std::vector<int> area(s.components + 1, 0), outside(s.components + 1, 0), in_boxes(s.components + 1, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int l = s.labels.at<int>(v, u);
      if (!l) continue;
      ++area[l];
      if (in_any.at<uchar>(v, u))
        ++in_boxes[l];
      else
        ++outside[l];
    }

  // Each box's candidate pixels: the components that make its object.
  std::vector<cv::Mat> candidate(n);
  std::vector<int> first_piece(n, 0);  // label of each box's primary piece (0: none)
  std::vector<std::map<int, Part>> parts_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!out.errors[i].empty()) continue;
    const cv::Rect& b = box[i];
    int valid = 0, above = 0;
    std::map<int, Part>& parts = parts_of[i];
    for (int v = b.y; v < b.y + b.height; ++v)
      for (int u = b.x; u < b.x + b.width; ++u) {
        if (s.points.at<cv::Vec3f>(v, u)[2] <= 0) continue;
        ++valid;
        if (s.foreground.at<uchar>(v, u)) ++above;
        const int l = s.labels.at<int>(v, u);
        if (!l) continue;
        Part& p = parts[l];
        if (p.in_box == 0) p.bounds = cv::Rect(u, v, 1, 1);
        p.label = l;
        ++p.in_box;
        p.bounds |= cv::Rect(u, v, 1, 1);
        p.depths.push_back(s.points.at<cv::Vec3f>(v, u)[2]);
      }
    if (valid == 0) {
      out.errors[i] = fmt::format("none of the {} pixels in its box {} has valid depth", b.area(), RectText(b));
      continue;
    }
    if (parts.empty()) {
      out.errors[i] = fmt::format(
          "nothing in its box {} stands above the support plane: of its {} pixels with valid depth, {} lie on the "
          "plane or flat on it and {} form only specks",
          RectText(b), valid, valid - above, above);
      continue;
    }
    // The object fills its box, ends inside the boxes (what continues far
    // beyond them is a wall or unannotated clutter) and is mostly this box's
    // (a neighbour entering it lies mostly in its own).
    for (auto& [l, p] : parts) {
      std::sort(p.depths.begin(), p.depths.end());
      const double leak = double(outside[l]) / area[l];
      const double share = double(p.in_box) / std::max(1, in_boxes[l]);
      p.score = BoxIoU(p.bounds, b) * (1.0 - leak) * share;
    }
    const Part* primary = nullptr;
    for (const auto& [l, p] : parts)
      if (!primary || p.score > primary->score || (p.score == primary->score && p.in_box > primary->in_box))
        primary = &p;
    first_piece[i] = primary->label;
  }
  // A box inside another box (a night stand's inside a bed's) whose best
  // piece is also the outer box's best piece holds a part of the outer object
  // in front of its own (the bed's foot hiding most of the night stand). Its
  // object is then its best piece behind that one, when it has one. Every
  // box is judged by the best pieces as they were, whatever order the boxes
  // come in.
  const std::vector<int> best_piece = first_piece;
  for (std::size_t i = 0; i < n; ++i) {
    bool shared_with_outer = false;
    for (std::size_t j = 0; j < n && best_piece[i]; ++j)
      shared_with_outer |= j != i && best_piece[j] == best_piece[i] && box[i] != box[j] && (box[i] & box[j]) == box[i];
    if (!shared_with_outer) continue;
    const float front_z = parts_of[i].at(best_piece[i]).Quantile(0.5);
    const Part* behind = nullptr;
    for (const auto& [l, p] : parts_of[i])
      if (p.score > 0 && p.Quantile(0.5) > front_z + StepTolerance(o, front_z) && (!behind || p.score > behind->score))
        behind = &p;
    if (behind) first_piece[i] = behind->label;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!first_piece[i]) continue;
    const cv::Rect& b = box[i];
    const std::map<int, Part>& parts = parts_of[i];
    const Part* primary = &parts.at(first_piece[i]);
    std::vector<int> chosen{primary->label};
    cv::Rect bounds = primary->bounds;
    const float first_near = primary->Quantile(0.02), first_far = primary->Quantile(0.98);
    float near = first_near, far = first_far;
    // Pieces of the same object cut apart by a thin occluder or a depth hole
    // (a bed's footboard, mattress and headboard): inside the boxes, filling
    // its box better, and no further in depth from the first piece than half
    // the box is wide at that depth (an object is about as deep as wide).
    // Further back, a piece may still follow on from those taken (a bed seen
    // from its foot: mattress, then pillows, then headboard): it touches them
    // with a depth step there within that same margin, and the object's depth
    // range grows by it.
    const double width_m = s.fx_px > 0 ? b.width * primary->Quantile(0.5) / s.fx_px : 0.0;
    const double tol = std::max(StepTolerance(o, primary->Quantile(0.5)), o.piece_depth_per_width * width_m);
    std::vector<const Part*> rest;
    for (const auto& [l, p] : parts)
      if (l != primary->label) rest.push_back(&p);
    std::sort(rest.begin(), rest.end(), [](const Part* a, const Part* b) { return a->in_box > b->in_box; });
    candidate[i] = cv::Mat::zeros(h, w, CV_8U);
    // A piece's pixels in the box lie within its bounds there.
    auto take = [&](const Part& p) {
      chosen.push_back(p.label);
      candidate[i](p.bounds).setTo(255, s.labels(p.bounds) == p.label);
    };
    take(*primary);
    for (bool grew = true; grew;) {
      grew = false;
      for (const Part* p : rest) {
        if (std::find(chosen.begin(), chosen.end(), p->label) != chosen.end()) continue;
        const float med = p->Quantile(0.5);
        if (med < near - tol || med > far + tol) continue;
        if (double(outside[p->label]) / area[p->label] > 0.5) continue;
        if (double(p->in_box) / std::max(1, in_boxes[p->label]) < 0.5) continue;
        if (med < first_near - tol || med > first_far + tol) {
          const std::optional<double> step = ContactStep(s, p->label, p->bounds, candidate[i], o.piece_touch_px);
          if (!step || *step > tol) continue;
        }
        const cv::Rect grown = bounds | p->bounds;
        if (BoxIoU(grown, b) < BoxIoU(bounds, b)) continue;
        bounds = grown;
        take(*p);
        near = std::min(near, p->Quantile(0.02));
        far = std::max(far, p->Quantile(0.98));
        grew = true;
      }
    }
  }

  // Contested pixels go to the object whose uncontested surface is nearest
  // along the surface (Dijkstra over 3D steps from every object's own pixels).
  cv::Mat claims = cv::Mat::zeros(h, w, CV_32S);
  for (std::size_t i = 0; i < n; ++i)
    if (!candidate[i].empty()) cv::add(claims, cv::Scalar(1), claims, candidate[i]);
  cv::Mat owner(h, w, CV_32S, cv::Scalar(-1));
  cv::Mat cost(h, w, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  using Item = std::pair<float, int>;  // cost, pixel index
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  std::vector<bool> seeded(n, false);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (claims.at<int>(v, u) != 1) continue;
      for (std::size_t i = 0; i < n; ++i)
        if (!candidate[i].empty() && candidate[i].at<uchar>(v, u)) {
          owner.at<int>(v, u) = int(i);
          cost.at<float>(v, u) = 0;
          queue.push({0.0f, v * w + u});
          seeded[i] = true;
        }
    }
  // An object with no pixel of its own (its box inside another's, as a night
  // stand's inside a bed's) starts from all its candidate pixels but those of
  // another object's first piece (a dark or distant object is often many
  // small pieces, and a seed in one of them would leave the rest to nobody),
  // or failing that from its candidate pixel nearest its box centre.
  for (std::size_t i = 0; i < n; ++i) {
    if (candidate[i].empty() || seeded[i]) continue;
    auto seed = [&](const cv::Point& p) {
      owner.at<int>(p) = int(i);
      cost.at<float>(p) = 0;
      queue.push({0.0f, p.y * w + p.x});
      seeded[i] = true;
    };
    for (int v = box[i].y; v < box[i].y + box[i].height; ++v)
      for (int u = box[i].x; u < box[i].x + box[i].width; ++u) {
        if (!candidate[i].at<uchar>(v, u) || owner.at<int>(v, u) >= 0) continue;
        const int l = s.labels.at<int>(v, u);
        bool others = false;
        for (std::size_t j = 0; j < n; ++j) others |= j != i && first_piece[j] == l;
        if (!others) seed({u, v});
      }
    if (seeded[i]) continue;
    const cv::Point2d c(box[i].x + box[i].width / 2.0, box[i].y + box[i].height / 2.0);
    std::vector<cv::Point> pts;
    cv::findNonZero(candidate[i], pts);
    if (pts.empty()) continue;
    seed(*std::min_element(pts.begin(), pts.end(), [&](const cv::Point& a, const cv::Point& b) {
      return std::hypot(a.x - c.x, a.y - c.y) < std::hypot(b.x - c.x, b.y - c.y);
    }));
  }
  while (!queue.empty()) {
    const auto [c, idx] = queue.top();
    queue.pop();
    const cv::Point p(idx % w, idx / w);
    if (c > cost.at<float>(p)) continue;
    const int i = owner.at<int>(p);
    const cv::Vec3f& a = s.points.at<cv::Vec3f>(p);
    for (const cv::Point d : kNeighbours) {
      const cv::Point q = p + d;
      if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h || claims.at<int>(q) < 2) continue;
      if (!candidate[i].at<uchar>(q)) continue;
      if (s.labels.at<int>(q) != s.labels.at<int>(p)) continue;  // a step off the surface, not along it
      const cv::Vec3b ca = bgr.at<cv::Vec3b>(p), cb = bgr.at<cv::Vec3b>(q);
      const double colour = cv::norm(cv::Vec3d(ca[0] - cb[0], ca[1] - cb[1], ca[2] - cb[2])) / (255.0 * std::sqrt(3.0));
      const float step = float(cv::norm(s.points.at<cv::Vec3f>(q) - a) + o.colour_step_m * colour);
      if (c + step < cost.at<float>(q)) {
        cost.at<float>(q) = c + step;
        owner.at<int>(q) = i;
        queue.push({c + step, q.y * w + q.x});
      }
    }
  }

  std::vector<cv::Mat> depth_masks(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (candidate[i].empty()) continue;
    cv::Mat m = (owner == int(i)) & candidate[i];
    if (o.close_radius_px > 0) {
      // Depth holes and edge dropouts inside the object close up; what is
      // claimed by another object stays out.
      const int k = 2 * o.close_radius_px + 1;
      cv::Mat closed;
      cv::morphologyEx(m, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
      closed &= (owner == int(i)) | (owner < 0);
      cv::Mat box_only = cv::Mat::zeros(h, w, CV_8U);
      box_only(box[i]).setTo(255);
      m = closed & box_only;
    }
    cv::morphologyEx(m, m, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
    if (cv::countNonZero(m) == 0) {
      out.errors[i] = fmt::format("every pixel above the support plane in its box {} belongs to another object",
                                  RectText(box[i]));
      continue;
    }
    depth_masks[i] = m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (depth_masks[i].empty()) continue;
    out.masks[i] = o.refine_band_px > 0
                       ? RefineEdge(bgr, s, depth_masks, i, box[i], o.refine_band_px, o.sure_core_px)
                       : depth_masks[i];
  }
  return out;
}

RgbdSegmenter::RgbdSegmenter(RgbdOptions options) : options_(options) {}

cv::Mat RgbdSegmenter::Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const {
  const int id = prompt.object_id;
  if (!prompt.box) throw Error(fmt::format("rgbd: object {} has no box prompt", id));
  if (prompt.depth_m.empty() || !prompt.camera) throw Error(fmt::format("rgbd: object {} needs depth and a camera", id));
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("rgbd: image must be 8-bit BGR");
  if (prompt.depth_m.size() != bgr.size() || prompt.camera->width != bgr.cols || prompt.camera->height != bgr.rows)
    throw Error(fmt::format("rgbd: depth and camera must match the {}x{} image", bgr.cols, bgr.rows));
  std::vector<BoxPrompt> boxes{{id, *prompt.box}};
  for (const auto& [other, b] : prompt.other_boxes) boxes.push_back({other, b});
  std::vector<cv::Rect> exclude;
  for (const BoxPrompt& b : boxes) exclude.push_back(b.box);
  const SupportAnalysis support = AnalyzeSupport(prompt.depth_m, *prompt.camera, prompt.support_plane, exclude, options_);
  const JointMasks joint = SegmentBoxesJointly(bgr, support, boxes, options_);
  if (!joint.errors[0].empty()) throw Error(fmt::format("rgbd: object {}: {}", id, joint.errors[0]));
  return joint.masks[0];
}

}  // namespace spatialpin

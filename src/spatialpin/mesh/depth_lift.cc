#include "spatialpin/mesh/depth_lift.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "spatialpin/mesh/convex_hull.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Neighbouring pixels lie on one surface when their depths differ by less
// than this (an occluding edge is a jump; the sensor's noise grows with depth).
constexpr double kStepAbsM = 0.012;
constexpr double kStepRel = 0.02;

double Median(std::vector<double> v) {
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct SurfacePieces {
  cv::Mat label;                            // CV_32S piece index, -1 outside the mask or without depth
  std::vector<std::vector<double>> depths;  // per piece
  int largest = -1;
};

SurfacePieces DepthConnectedPieces(const cv::Mat& mask, const cv::Rect& box, const cv::Mat& depth_m) {
  SurfacePieces p;
  p.label = cv::Mat(mask.size(), CV_32S, cv::Scalar(-1));
  std::vector<bool> seen(std::size_t(box.area()), false);
  std::vector<cv::Point> members;
  for (int v0 = box.y; v0 < box.y + box.height; ++v0)
    for (int u0 = box.x; u0 < box.x + box.width; ++u0) {
      auto visited = [&](const cv::Point& q) { return seen[std::size_t(q.y - box.y) * box.width + (q.x - box.x)]; };
      auto valid = [&](const cv::Point& q) { return mask.at<uint8_t>(q) && depth_m.at<float>(q) > 0; };
      if (!valid({u0, v0}) || visited({u0, v0})) continue;
      const int k = int(p.depths.size());
      p.depths.emplace_back();
      members.assign(1, {u0, v0});
      seen[std::size_t(v0 - box.y) * box.width + (u0 - box.x)] = true;
      for (std::size_t i = 0; i < members.size(); ++i) {
        const cv::Point q = members[i];
        const float z = depth_m.at<float>(q);
        p.label.at<int>(q) = k;
        p.depths[k].push_back(z);
        const double tol = std::max(kStepAbsM, kStepRel * z);
        for (const cv::Point d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
          const cv::Point r = q + d;
          if (!box.contains(r) || visited(r) || !valid(r) || std::abs(depth_m.at<float>(r) - z) >= tol) continue;
          seen[std::size_t(r.y - box.y) * box.width + (r.x - box.x)] = true;
          members.push_back(r);
        }
      }
      if (p.largest < 0 || p.depths[k].size() > p.depths[p.largest].size()) p.largest = k;
    }
  return p;
}

// What stands against a wall or another surface reaches back to it: the
// sensor sees that surface around the object's silhouette, a little behind
// its visible part. The depth (camera z) of the surface seen just outside
// the mask, above the support plane and behind the object's farthest visible
// point, when it lies within the object's own visible width behind its
// front; 0 when there is none (the object stands free).
double BackgroundDepthBehind(const PinholeCamera& camera, const cv::Mat& mask, const cv::Rect& box, const cv::Mat& depth_m,
                             const std::vector<Eigen::Vector3d>& visible, const Eigen::Vector3d& up, double offset,
                             const DepthLiftOptions& opt) {
  if (opt.back_reach_per_width <= 0 || visible.empty()) return 0;
  double near = 1e9, far = 0;
  Eigen::Vector3d lo = visible.front(), hi = visible.front();
  for (const Eigen::Vector3d& p : visible) {
    near = std::min(near, p.z()), far = std::max(far, p.z());
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  const double width = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const int inner_px = 3, outer_px = std::max(6, int(std::lround(opt.back_ring_fraction * std::max(box.width, box.height))));
  cv::Mat ring_outer, ring_inner;
  cv::dilate(mask, ring_outer, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * outer_px + 1, 2 * outer_px + 1}));
  cv::dilate(mask, ring_inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * inner_px + 1, 2 * inner_px + 1}));
  const cv::Mat ring = ring_outer & ~ring_inner;
  std::vector<double> behind;
  int around = 0, beyond = 0;
  for (int v = 0; v < ring.rows; ++v)
    for (int u = 0; u < ring.cols; ++u) {
      if (!ring.at<uint8_t>(v, u)) continue;
      const float z = depth_m.at<float>(v, u);
      if (!(z > 0)) continue;
      const Eigen::Vector3d q = camera.BackProject({double(u), double(v)}, z);
      if (up.dot(q) + offset < opt.back_min_height_m) continue;  // the floor or the table
      if (z <= near) continue;  // an occluder, not what the object stands against
      ++around;
      if (z <= far + std::max(kStepAbsM, kStepRel * z)) continue;  // beside it, or its own
      ++beyond;
      if (z <= near + opt.back_reach_per_width * width) behind.push_back(z);
    }
  // That surface must make up much of the surroundings, and most of what is
  // seen beyond the object, or it shows past the object's edge only here and
  // there (a doorway, a window).
  if (behind.empty() || behind.size() < opt.back_min_share * around || 2 * behind.size() < std::size_t(beyond)) return 0;
  return Median(behind);
}

}  // namespace

TriangleMesh DepthLift(const PinholeCamera& camera, const cv::Mat& mask, const cv::Mat& depth_m,
                       const DepthLiftOptions& opt) {
  cv::Mat inner = mask;
  if (opt.erode_px > 0) {
    cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_RECT, {2 * opt.erode_px + 1, 2 * opt.erode_px + 1}));
    if (cv::countNonZero(inner) < 20) inner = mask;
  }
  const cv::Rect box = cv::boundingRect(inner);
  const int stride = std::max(1, static_cast<int>(std::ceil(std::max(box.width, box.height) / double(opt.max_grid))));

  // The object's surface is depth-continuous: pixels joined by small depth
  // steps form pieces, and the largest piece is the object. Other pieces
  // count when they lie within its depth span (a face cut off by a depth
  // hole); what lies beyond it is background seen through the mask's edge.
  // (A band around the median depth would also cut off an object's own faces
  // that recede from the camera, such as a box's top seen from above.)
  const SurfacePieces pieces = DepthConnectedPieces(inner, box, depth_m);
  if (pieces.largest < 0) throw Error("depth-lift: fewer than 20 mask pixels have valid depth");
  std::vector<double> depths = pieces.depths[pieces.largest];
  if (depths.size() < 20) throw Error("depth-lift: fewer than 20 mask pixels have valid depth");
  std::sort(depths.begin(), depths.end());
  const double med = depths[depths.size() / 2];
  std::vector<double> dev(depths.size());
  for (size_t i = 0; i < depths.size(); ++i) dev[i] = std::abs(depths[i] - med);
  const double band = std::max(opt.outlier_floor_m, opt.outlier_mads * 1.4826 * Median(dev));
  const double near = depths[depths.size() / 50] - band, far = depths[depths.size() - 1 - depths.size() / 50] + band;
  std::vector<bool> keep(pieces.depths.size(), false);
  for (size_t k = 0; k < pieces.depths.size(); ++k) {
    const std::vector<double>& d = pieces.depths[k];
    if (d.empty()) continue;
    const double m = Median(d);
    keep[k] = int(k) == pieces.largest || (m >= near && m <= far);
  }
  auto usable = [&](int u, int v) {
    const int k = pieces.label.at<int>(v, u);
    return k >= 0 && keep[k];
  };

  // Visible surface on the sampling grid, plus every border pixel so the rim
  // (and with it the centre estimate) is not thinned by the stride.
  std::vector<Eigen::Vector3d> surface, rim;
  for (int v = box.y; v < box.y + box.height; v += stride)
    for (int u = box.x; u < box.x + box.width; u += stride)
      if (usable(u, v)) surface.push_back(camera.BackProject({u, v}, depth_m.at<float>(v, u)));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(inner.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  // On a smooth body the depth falls off like sqrt(distance) toward the true
  // silhouette, so the border pixel is seen in front of it. Each rim depth is
  // extrapolated half a pixel outward under that profile from the pixel
  // itself and one 2 px further in (along the distance transform's gradient).
  cv::Mat inside_distance;
  cv::distanceTransform(inner, inside_distance, cv::DIST_L2, 5);
  std::vector<Eigen::Vector3d> rim_corrected;
  // A border pixel without usable depth (the projector's shadow beside a
  // nearer object, a dark or grazing face, background depth where the colour
  // edge and the depth edge disagree) still marks the silhouette: it takes
  // the depth of the nearest usable pixel, if one is near. Dropping it would
  // pull the rim, and with it the centre, toward the side that has depth.
  cv::Mat no_depth(inner.size(), CV_8U, cv::Scalar(255)), to_usable, nearest;
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u)
      if (usable(u, v)) no_depth.at<uint8_t>(v, u) = 0;
  cv::distanceTransform(no_depth, to_usable, nearest, cv::DIST_L2, 5, cv::DIST_LABEL_PIXEL);
  std::vector<cv::Point> labelled(1);
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u)
      if (!no_depth.at<uint8_t>(v, u)) {
        const int l = nearest.at<int>(v, u);
        if (l >= int(labelled.size())) labelled.resize(l + 1);
        labelled[l] = {u, v};
      }
  const double fill_px = opt.rim_fill_fraction * std::max(box.width, box.height);
  for (const auto& c : contours)
    for (const auto& p : c) {
      if (!usable(p.x, p.y)) {
        const int l = nearest.at<int>(p.y, p.x);
        if (to_usable.at<float>(p.y, p.x) > fill_px || l <= 0 || l >= int(labelled.size())) continue;
        const Eigen::Vector3d q = camera.BackProject({p.x, p.y}, depth_m.at<float>(labelled[l]));
        rim.push_back(q);
        rim_corrected.push_back(q);
        continue;
      }
      const double z1 = depth_m.at<float>(p.y, p.x);
      rim.push_back(camera.BackProject({p.x, p.y}, z1));
      const int x0 = std::clamp(p.x - 1, 0, inner.cols - 1), x1 = std::clamp(p.x + 1, 0, inner.cols - 1);
      const int y0 = std::clamp(p.y - 1, 0, inner.rows - 1), y1 = std::clamp(p.y + 1, 0, inner.rows - 1);
      Eigen::Vector2d g(inside_distance.at<float>(p.y, x1) - inside_distance.at<float>(p.y, x0),
                        inside_distance.at<float>(y1, p.x) - inside_distance.at<float>(y0, p.x));
      double z_rim = z1;
      if (g.norm() > 1e-6) {
        g.normalize();
        const int qx = static_cast<int>(std::lround(p.x + 2.0 * g.x())), qy = static_cast<int>(std::lround(p.y + 2.0 * g.y()));
        if (qx >= 0 && qy >= 0 && qx < inner.cols && qy < inner.rows && usable(qx, qy)) {
          const double z2 = depth_m.at<float>(qy, qx);
          // sqrt profile through (0.5 px, z1) and (2.5 px, z2), evaluated at 0 px.
          const double slope = (z1 - z2) / (std::sqrt(2.5) - std::sqrt(0.5));
          if (slope > 0) z_rim = z1 + std::min(slope * std::sqrt(0.5), opt.outlier_floor_m);
        }
      }
      rim_corrected.push_back(camera.BackProject({p.x, p.y}, z_rim));
    }
  if (surface.size() < 4) throw Error("depth-lift: too few valid surface points");
  if (rim.size() < 4) rim = rim_corrected = surface;

  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const auto& p : rim_corrected) center += p;
  center /= static_cast<double>(rim_corrected.size());

  std::vector<Eigen::Vector3d> points = surface;
  points.insert(points.end(), rim.begin(), rim.end());
  if (opt.completion == DepthLiftOptions::Completion::kSupported && opt.support_plane_camera) {
    const Eigen::Vector3d up = opt.support_plane_camera->head<3>();
    const double offset = opt.support_plane_camera->w();
    // The object continues, hidden behind what is seen of it, to the surface
    // it stands against: each visible point moved back along the line of
    // sight to its centre (a prism, as wide as its front).
    const double back = BackgroundDepthBehind(camera, inner, box, depth_m, points, up, offset, opt);
    const Eigen::Vector3d sight = center / center.z();
    const size_t visible = points.size();
    for (std::size_t i = 0; back > 0 && i < visible; ++i)
      if (points[i].z() < back) points.push_back(points[i] + (back - points[i].z()) * sight);
    const size_t n = points.size();
    // The sensor saw nothing in front of q when the ray to q meets the
    // surface at or before it, or has no depth, or leaves the image.
    auto hidden = [&](const Eigen::Vector3d& q) {
      if (q.z() <= 0) return false;
      const Eigen::Vector2d uv = camera.Project(q);
      const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
      if (u < 0 || v < 0 || u >= depth_m.cols || v >= depth_m.rows) return true;
      const float d = depth_m.at<float>(v, u);
      return !(d > 0) || d <= q.z() + std::max(opt.outlier_floor_m / 3.0, 0.02 * q.z());
    };
    cv::Mat silhouette;
    if (!opt.silhouette.empty()) {
      if (opt.silhouette.size() != mask.size() || opt.silhouette.type() != CV_8UC1)
        throw Error("depth-lift: the silhouette must be CV_8U of the mask's size");
      cv::dilate(opt.silhouette | mask, silhouette, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
    }
    // How far down a point's column stays inside the silhouette.
    auto silhouette_drop = [&](const Eigen::Vector3d& p, double height) {
      if (silhouette.empty()) return height;
      const int steps = std::clamp(int(std::ceil(height / 0.02)), 4, 200);
      for (int i = 1; i <= steps; ++i) {
        const Eigen::Vector3d q = p - (height * i / steps) * up;
        if (q.z() <= 0) return height * (i - 1) / steps;
        const Eigen::Vector2d uv = camera.Project(q);
        const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
        if (u < 0 || v < 0 || u >= depth_m.cols || v >= depth_m.rows) return height;  // it leaves the image
        if (!silhouette.at<uint8_t>(v, u)) return height * (i - 1) / steps;
      }
      return height;
    };
    // Resting on the plane: the column under a point, if hidden all the way,
    // unless the silhouette ends well above the plane.
    auto drop = [&](const Eigen::Vector3d& p) {
      const double to_plane = up.dot(p) + offset;
      double height = silhouette_drop(p, to_plane);
      // A silhouette that ends just above the plane ends at its contact (the
      // mask misses the foot by a few pixels); one that ends high above it
      // rests on something else.
      if (to_plane - height <= std::max(0.05, 0.5 * height)) height = to_plane;
      if (height <= 0) return;
      for (double t : {0.25, 0.5, 0.75, 1.0})
        if (!hidden(p - t * height * up)) return;
      points.push_back(p - height * up);
    };
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p = points[i];
      drop(p);
      // The back reached against a wall is hidden behind the visible front;
      // mirrored, it would lie in front of that front, which the sensor saw.
      if (i >= visible) continue;
      const Eigen::Vector3d mirrored = 2.0 * center - p;
      if (!hidden(mirrored)) continue;
      points.push_back(mirrored);
      drop(mirrored);
    }
  } else {
    for (size_t i = 0, n = points.size(); i < n; ++i) points.push_back(2.0 * center - points[i]);
  }
  if (opt.support_plane_camera) {
    const Eigen::Vector3d normal = opt.support_plane_camera->head<3>();
    const double offset = opt.support_plane_camera->w();
    for (auto& p : points) {
      const double below = normal.dot(p) + offset;
      if (below < 0) p -= below * normal;
    }
  }
  return ConvexHull(points);
}

}  // namespace spatialpin

#include "spatialpin/mesh/depth_lift.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "spatialpin/mesh/convex_hull.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

double Median(std::vector<double> v) {
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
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

  std::vector<double> depths;
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u)
      if (inner.at<uint8_t>(v, u) && depth_m.at<float>(v, u) > 0) depths.push_back(depth_m.at<float>(v, u));
  if (depths.size() < 20) throw Error("depth-lift: fewer than 20 mask pixels have valid depth");
  const double med = Median(depths);
  std::vector<double> dev(depths.size());
  for (size_t i = 0; i < depths.size(); ++i) dev[i] = std::abs(depths[i] - med);
  const double band = std::max(opt.outlier_floor_m, opt.outlier_mads * 1.4826 * Median(dev));
  auto usable = [&](int u, int v) {
    const float d = depth_m.at<float>(v, u);
    return inner.at<uint8_t>(v, u) && d > 0 && std::abs(d - med) <= band;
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
  for (const auto& c : contours)
    for (const auto& p : c) {
      if (!usable(p.x, p.y)) continue;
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
  const size_t n = points.size();
  if (opt.completion == DepthLiftOptions::Completion::kSupported && opt.support_plane_camera) {
    const Eigen::Vector3d up = opt.support_plane_camera->head<3>();
    const double offset = opt.support_plane_camera->w();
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
    // Resting on the plane: the column under a point, if hidden all the way.
    auto drop = [&](const Eigen::Vector3d& p) {
      const double height = up.dot(p) + offset;
      if (height <= 0) return;
      for (double t : {0.25, 0.5, 0.75, 1.0})
        if (!hidden(p - t * height * up)) return;
      points.push_back(p - height * up);
    };
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p = points[i];
      drop(p);
      const Eigen::Vector3d mirrored = 2.0 * center - p;
      if (!hidden(mirrored)) continue;
      points.push_back(mirrored);
      drop(mirrored);
    }
  } else {
    for (size_t i = 0; i < n; ++i) points.push_back(2.0 * center - points[i]);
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

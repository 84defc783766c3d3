#include "spatialpin/models/backends/box_depth_segmenter.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

double BoxIoU(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

struct Component {
  int label = 0;
  int area = 0;
  cv::Rect bounds;  // image coordinates
  double depth_min = 0, depth_max = 0, depth_median = 0;
  int border_px = 0, leak_px = 0;  // on the box's edge; of those, continuing outside it
  // Another object entering the box is cut by its edge and continues beyond
  // it; the object itself ends inside its own box.
  double Score(const cv::Rect& box) const {
    return BoxIoU(bounds, box) * (border_px > 0 ? 1.0 - double(leak_px) / border_px : 1.0);
  }
};

}  // namespace

std::vector<Eigen::Vector3d> PlaneFitPoints(const cv::Mat& depth_m, const PinholeCamera& camera,
                                            const std::vector<cv::Rect>& exclude, int stride_px) {
  if (depth_m.type() != CV_32FC1 || depth_m.cols != camera.width || depth_m.rows != camera.height) {
    throw Error("support plane: depth must be CV_32F of the camera's size");
  }
  const int stride = std::max(1, stride_px);
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < depth_m.rows; v += stride) {
    for (int u = 0; u < depth_m.cols; u += stride) {
      const float z = depth_m.at<float>(v, u);
      if (!(z > 0) || !std::isfinite(z)) continue;
      const cv::Point p(u, v);
      if (std::any_of(exclude.begin(), exclude.end(), [&](const cv::Rect& r) { return r.contains(p); })) continue;
      points.push_back(camera.BackProject({double(u), double(v)}, z));
    }
  }
  return points;
}

Plane FitSupportPlane(const cv::Mat& depth_m, const PinholeCamera& camera, const std::vector<cv::Rect>& exclude,
                      const PlaneFitOptions& options, int stride_px) {
  const std::vector<Eigen::Vector3d> points = PlaneFitPoints(depth_m, camera, exclude, stride_px);
  if (points.size() < 3) throw Error("support plane: fewer than 3 valid depth pixels outside the object boxes");
  return FitSupportPlaneRansac(points, options).plane;
}

BoxDepthSegmenter::BoxDepthSegmenter(BoxDepthOptions options) : options_(options) {}

cv::Mat BoxDepthSegmenter::Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const {
  const int id = prompt.object_id;
  if (!prompt.box) throw Error(fmt::format("box-depth: object {} has no box prompt", id));
  if (prompt.depth_m.empty() || !prompt.camera) {
    throw Error(fmt::format("box-depth: object {} needs depth and a camera", id));
  }
  const cv::Mat& depth = prompt.depth_m;
  const PinholeCamera& camera = *prompt.camera;
  if (depth.type() != CV_32FC1 || depth.size() != bgr.size() || camera.width != bgr.cols ||
      camera.height != bgr.rows) {
    throw Error(fmt::format("box-depth: depth (CV_32F) and camera must match the {}x{} image", bgr.cols, bgr.rows));
  }
  const cv::Rect box = *prompt.box & cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8UC1);
  if (box.area() == 0) return mask;

  const Plane plane = (prompt.support_plane ? *prompt.support_plane
                                            : FitSupportPlane(depth, camera, {box}, options_.plane_fit,
                                                              options_.plane_stride_px))
                          .OrientedToward(Eigen::Vector3d::Zero());

  auto is_above = [&](int u, int v) {
    const float z = depth.at<float>(v, u);
    if (!(z > 0) || !std::isfinite(z)) return false;
    return plane.SignedDistance(camera.BackProject({double(u), double(v)}, z)) > options_.min_height_m;
  };
  auto tolerance = [&](float z) { return std::max(options_.step_abs_m, options_.step_rel * z); };
  // Candidate pixels: valid depth, above the plane.
  cv::Mat above = cv::Mat::zeros(box.size(), CV_8UC1);
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) above.at<uchar>(y, x) = is_above(box.x + x, box.y + y);
  }

  // Depth-connected components (4-neighbourhood) by flood fill.
  cv::Mat labels = cv::Mat::zeros(box.size(), CV_32SC1);
  std::vector<Component> components;
  std::vector<float> depths;
  for (int y0 = 0; y0 < box.height; ++y0) {
    for (int x0 = 0; x0 < box.width; ++x0) {
      if (!above.at<uchar>(y0, x0) || labels.at<int>(y0, x0)) continue;
      Component c;
      c.label = int(components.size()) + 1;
      depths.clear();
      int xmin = x0, xmax = x0, ymin = y0, ymax = y0;
      std::queue<cv::Point> queue;
      queue.push({x0, y0});
      labels.at<int>(y0, x0) = c.label;
      while (!queue.empty()) {
        const cv::Point p = queue.front();
        queue.pop();
        const float z = depth.at<float>(box.y + p.y, box.x + p.x);
        depths.push_back(z);
        xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
        ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
        const double tol = tolerance(z);
        for (const cv::Point d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
          const cv::Point q = p + d;
          if (q.x < 0 || q.y < 0 || q.x >= box.width || q.y >= box.height) {
            const int u = box.x + q.x, v = box.y + q.y;
            if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
            ++c.border_px;
            if (is_above(u, v) && std::abs(depth.at<float>(v, u) - z) < tol) ++c.leak_px;
            continue;
          }
          if (!above.at<uchar>(q) || labels.at<int>(q)) continue;
          if (std::abs(depth.at<float>(box.y + q.y, box.x + q.x) - z) >= tol) continue;
          labels.at<int>(q) = c.label;
          queue.push(q);
        }
      }
      c.area = int(depths.size());
      c.bounds = cv::Rect(box.x + xmin, box.y + ymin, xmax - xmin + 1, ymax - ymin + 1);
      std::sort(depths.begin(), depths.end());
      c.depth_min = depths.front(), c.depth_max = depths.back(), c.depth_median = depths[depths.size() / 2];
      components.push_back(c);
    }
  }
  std::erase_if(components, [&](const Component& c) { return c.area < options_.min_component_px; });
  if (components.empty()) return mask;

  // The object fills its box: pick the component whose bounds fill it best
  // and that ends inside it (ties to the larger), then add components at its
  // depth that fill it more.
  std::sort(components.begin(), components.end(), [](const Component& a, const Component& b) { return a.area > b.area; });
  const auto primary = std::max_element(components.begin(), components.end(), [&](const Component& a, const Component& b) {
    return a.Score(box) < b.Score(box);
  });
  std::vector<int> chosen{primary->label};
  cv::Rect bounds = primary->bounds;
  const double tol = tolerance(float(primary->depth_median));
  for (const Component& c : components) {
    if (c.label == primary->label) continue;
    if (c.depth_median < primary->depth_min - tol || c.depth_median > primary->depth_max + tol) continue;
    const cv::Rect grown = bounds | c.bounds;
    if (BoxIoU(grown, box) > BoxIoU(bounds, box)) {
      bounds = grown;
      chosen.push_back(c.label);
    }
  }
  cv::Mat roi = mask(box);
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      const int l = labels.at<int>(y, x);
      if (l && std::find(chosen.begin(), chosen.end(), l) != chosen.end()) roi.at<uchar>(y, x) = 255;
    }
  }
  if (options_.open_radius_px > 0) {
    const int k = 2 * options_.open_radius_px + 1;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  }
  return mask;
}

}  // namespace spatialpin

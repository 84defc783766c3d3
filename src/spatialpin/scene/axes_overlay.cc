#include "spatialpin/scene/axes_overlay.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {

namespace {

// Pixel to integer, bounded so that a point just in front of the near plane
// cannot overflow; the bound is far outside any image, so clipping is unchanged
// in direction for all practical purposes.
cv::Point2l ToPixel(const Eigen::Vector2d& uv) {
  constexpr double kBound = 1e12;
  return {std::llround(std::clamp(uv.x(), -kBound, kBound)), std::llround(std::clamp(uv.y(), -kBound, kBound))};
}

void DrawAxis(cv::Mat& image, const PinholeCamera& camera, Eigen::Vector3d from, Eigen::Vector3d to,
              const cv::Scalar& colour, const AxesOverlayOptions& opt) {
  if (from.z() < opt.near_m && to.z() < opt.near_m) return;
  bool arrow = true;
  auto cut = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {  // a behind, b in front
    const double t = (opt.near_m - a.z()) / (b.z() - a.z());
    return Eigen::Vector3d(a + t * (b - a));
  };
  if (from.z() < opt.near_m) from = cut(from, to);
  if (to.z() < opt.near_m) {
    to = cut(to, from);
    arrow = false;
  }
  cv::Point2l p = ToPixel(camera.Project(from)), q = ToPixel(camera.Project(to));
  // Clip to the image plus a margin (so arrow heads near the border survive);
  // an end that moves loses its head.
  const long margin = 64;
  const cv::Point2l shift(margin, margin);
  cv::Point2l pc = p + shift, qc = q + shift;
  if (!cv::clipLine(cv::Size2l(image.cols + 2 * margin, image.rows + 2 * margin), pc, qc)) return;
  pc -= shift;
  qc -= shift;
  if (qc != q) arrow = false;
  const cv::Point a(static_cast<int>(pc.x), static_cast<int>(pc.y)), b(static_cast<int>(qc.x), static_cast<int>(qc.y));
  const double length = std::hypot(double(b.x - a.x), double(b.y - a.y));
  if (arrow && length > 0) {
    cv::arrowedLine(image, a, b, colour, opt.thickness_px, cv::LINE_8, 0, std::min(0.4, opt.arrow_head_px / length));
  } else {
    cv::line(image, a, b, colour, opt.thickness_px, cv::LINE_8);
  }
}

}  // namespace

cv::Mat DrawObjectAxes(const cv::Mat& bgr, const Scene& scene, const AxesOverlayOptions& opt) {
  if (bgr.type() != CV_8UC3) throw Error("axes overlay: the image must be 8-bit BGR (CV_8UC3)");
  if (bgr.cols != scene.camera.width || bgr.rows != scene.camera.height)
    throw Error(fmt::format("axes overlay: the image is {}x{} but the scene camera is {}x{}", bgr.cols, bgr.rows,
                            scene.camera.width, scene.camera.height));
  cv::Mat out = bgr.clone();
  const Rigid3 camera_from_world = scene.world_from_camera.Inverse();
  const cv::Scalar kColours[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};  // x red, y green, z blue (BGR)
  for (const SceneObject& o : scene.objects) {
    if (!o.ok) continue;
    const Eigen::Vector3d c_world = o.Center();
    const Eigen::Vector3d c_cam = camera_from_world * c_world;
    for (int i = 2; i >= 0; --i) {  // x last, on top
      const double half = std::max(0.5 * std::abs(o.size_m[i]), opt.min_half_length_m);
      DrawAxis(out, scene.camera, c_cam, camera_from_world * Eigen::Vector3d(c_world + half * o.Axis(i)),
               kColours[i], opt);
    }
  }
  // Labels after all axes so no arrow covers an id.
  for (const SceneObject& o : scene.objects) {
    if (!o.ok) continue;
    const Eigen::Vector3d c_cam = camera_from_world * o.Center();
    if (c_cam.z() < opt.near_m) continue;
    const Eigen::Vector2d uv = scene.camera.Project(c_cam);
    if (!scene.camera.InImage(uv)) continue;
    const cv::Point at(static_cast<int>(std::lround(uv.x())) + 5, static_cast<int>(std::lround(uv.y())) - 5);
    const std::string text = std::to_string(o.id);
    cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace spatialpin

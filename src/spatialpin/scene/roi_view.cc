#include "spatialpin/scene/roi_view.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "spatialpin/render/rasterizer.h"

namespace spatialpin {

RoiView MakeRoiView(const PinholeCamera& camera, const cv::Mat& shape_mask, const cv::Mat& visible,
                    const cv::Mat& depth_m, int max_side, double margin) {
  const cv::Rect box = cv::boundingRect(shape_mask);
  const int mx = static_cast<int>(std::ceil(box.width * margin)) + 2;
  const int my = static_cast<int>(std::ceil(box.height * margin)) + 2;
  // The ROI may extend past the image: the padding is background, and the
  // render covers it all the same.
  const cv::Rect roi(box.x - mx, box.y - my, box.width + 2 * mx, box.height + 2 * my);
  const double s = std::min(1.0, static_cast<double>(max_side) / std::max(roi.width, roi.height));

  auto cut = [&](const cv::Mat& src, int interp) {
    cv::Mat padded(roi.size(), src.type(), cv::Scalar::all(0));
    const cv::Rect inside = roi & cv::Rect(0, 0, src.cols, src.rows);
    src(inside).copyTo(padded(inside - roi.tl()));
    if (s == 1.0) return padded;
    cv::Mat out;
    cv::resize(padded, out, cv::Size(), s, s, interp);
    return out;
  };
  auto cut_mask = [&](const cv::Mat& m) {
    cv::Mat out = cut(m, cv::INTER_AREA);
    cv::threshold(out, out, 127, 255, cv::THRESH_BINARY);
    return out;
  };

  RoiView v;
  v.camera = camera.Cropped(roi.x, roi.y, roi.width, roi.height).Scaled(s, s);
  v.shape_mask = cut_mask(shape_mask);
  v.camera.width = v.shape_mask.cols;
  v.camera.height = v.shape_mask.rows;
  v.visible_mask = visible.empty() ? v.shape_mask : cut_mask(visible);
  if (!depth_m.empty()) v.depth_m = cut(depth_m, cv::INTER_NEAREST_EXACT);
  v.shape_pixels = cv::countNonZero(v.shape_mask);
  return v;
}

RoiRender RenderInRoi(const RoiView& roi, const MaskMesh& mesh, const Sim3& camera_from_object, bool with_depth) {
  RoiRender out;
  if (!with_depth) {
    RenderMask(mesh, camera_from_object, roi.camera, out.mask);
    return out;
  }
  RenderItem item;
  item.mesh = &mesh.mesh();
  item.camera_from_object = camera_from_object;
  RenderLayers layers;
  layers.depth = true;
  RenderResult r = Render({item}, roi.camera, layers);
  out.mask = r.mask;
  out.depth = r.depth;
  return out;
}

double MaskIou(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat inter, uni;
  cv::bitwise_and(a, b, inter);
  cv::bitwise_or(a, b, uni);
  const int u = cv::countNonZero(uni);
  return u > 0 ? static_cast<double>(cv::countNonZero(inter)) / u : 0.0;
}

std::optional<double> MedianDepthOffset(const RoiView& roi, const RoiRender& render, double clip_m, int min_pixels) {
  if (roi.depth_m.empty() || render.depth.empty()) return std::nullopt;
  std::vector<double> diffs;
  for (int y = 0; y < roi.depth_m.rows; ++y) {
    const float* obs = roi.depth_m.ptr<float>(y);
    const float* ren = render.depth.ptr<float>(y);
    const uint8_t* vis = roi.visible_mask.ptr<uint8_t>(y);
    for (int x = 0; x < roi.depth_m.cols; ++x) {
      if (!vis[x] || obs[x] <= 0 || ren[x] <= 0) continue;
      const double d = obs[x] - ren[x];
      if (std::abs(d) <= clip_m) diffs.push_back(d);
    }
  }
  if (static_cast<int>(diffs.size()) < min_pixels) return std::nullopt;
  auto mid = diffs.begin() + diffs.size() / 2;
  std::nth_element(diffs.begin(), mid, diffs.end());
  return *mid;
}

}  // namespace spatialpin

#include "spatialpin/report/scene_svg.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/report/html_escape.h"

namespace spatialpin {
namespace {

constexpr double kWidthPx = 460;
constexpr double kMarginPx = 28;
constexpr std::array<const char*, 8> kPalette{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                              "#9467bd", "#8c564b", "#e377c2", "#17becf"};

// World (a, b) coordinates to SVG pixels: a to the right, b up the page.
struct View {
  int a = 0, b = 1;
  double min_a = 0, max_b = 0, scale = 1;  // px per metre
  double X(const Eigen::Vector3d& p) const { return kMarginPx + (p[a] - min_a) * scale; }
  double Y(const Eigen::Vector3d& p) const { return kMarginPx + (max_b - p[b]) * scale; }
};

std::string Svg(const Scene& scene, const std::optional<MapPath>& path, int a, int b, const char* a_label,
                const char* b_label, const char* title) {
  std::vector<Eigen::Vector3d> extent{Eigen::Vector3d::Zero()};  // the camera
  for (const SceneObject& o : scene.objects)
    if (o.ok)
      for (const auto& c : BoxCorners(o)) extent.push_back(c);
  if (path) extent.insert(extent.end(), path->points_m.begin(), path->points_m.end());
  double min_a = extent[0][a], max_a = min_a, min_b = extent[0][b], max_b = min_b;
  for (const auto& p : extent) {
    min_a = std::min(min_a, p[a]);
    max_a = std::max(max_a, p[a]);
    min_b = std::min(min_b, p[b]);
    max_b = std::max(max_b, p[b]);
  }
  const double span = std::max({max_a - min_a, max_b - min_b, 0.1});
  View v{a, b, min_a, max_b, (kWidthPx - 2 * kMarginPx) / span};
  const double width = 2 * kMarginPx + (max_a - min_a) * v.scale;
  const double height = 2 * kMarginPx + (max_b - min_b) * v.scale + 16;

  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "role=\"img\"><title>{2}</title>"
      "<rect x=\"0\" y=\"0\" width=\"{0:.0f}\" height=\"{1:.0f}\" fill=\"#fafafa\" stroke=\"#ccc\"/>",
      width, height, HtmlEscape(title));
  for (const SceneObject& o : scene.objects) {
    if (!o.ok) continue;
    std::vector<cv::Point2f> pts;
    for (const auto& c : BoxCorners(o)) pts.emplace_back(float(v.X(c)), float(v.Y(c)));
    std::vector<cv::Point2f> hull;
    cv::convexHull(pts, hull);
    std::string points;
    for (const auto& p : hull) points += fmt::format("{:.1f},{:.1f} ", p.x, p.y);
    const char* colour = kPalette[static_cast<size_t>(std::abs(o.id)) % kPalette.size()];
    s += fmt::format("<polygon points=\"{}\" fill=\"{}\" fill-opacity=\"0.35\" stroke=\"{}\" stroke-width=\"1.5\">"
                     "<title>{}</title></polygon>",
                     points, colour, colour, HtmlEscape(fmt::format("object {} ({})", o.id, o.name)));
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" text-anchor=\"middle\" "
                     "font-family=\"sans-serif\">{}</text>",
                     v.X(o.Center()), v.Y(o.Center()) + 4, o.id);
  }
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" fill=\"#333\"><title>camera</title></circle>",
                   v.X(origin), v.Y(origin));
  if (path && path->points_m.size() >= 2) {
    std::string d;
    for (size_t i = 0; i < path->points_m.size(); ++i)
      d += fmt::format("{}{:.1f},{:.1f} ", i == 0 ? "M" : "L", v.X(path->points_m[i]), v.Y(path->points_m[i]));
    s += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"#000\" stroke-width=\"2\" stroke-dasharray=\"5,3\"/>", d);
    s += fmt::format("<circle r=\"5\" fill=\"#e00\"><title>object {} along its trajectory</title>"
                     "<animateMotion dur=\"{:.2f}s\" repeatCount=\"indefinite\" path=\"{}\"/></circle>",
                     path->object, std::max(path->duration_s, 0.5), d);
  }
  // 10 cm scale bar and axis names along the bottom.
  const double bar_y = height - 10;
  s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#000\" "
                   "stroke-width=\"2\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\" font-size=\"11\" "
                   "font-family=\"sans-serif\">10 cm · {5} right, {6} up</text>",
                   kMarginPx, bar_y, kMarginPx + 0.1 * v.scale, kMarginPx + 0.1 * v.scale + 6, bar_y + 4,
                   HtmlEscape(a_label), HtmlEscape(b_label));
  s += "</svg>";
  return s;
}

}  // namespace

std::vector<Eigen::Vector3d> BoxCorners(const SceneObject& o) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    corners.push_back(o.world_from_object * Eigen::Vector3d(sign.cwiseProduct(o.size_m)));
  }
  return corners;
}

std::string TopDownSvg(const Scene& scene, const std::optional<MapPath>& path) {
  return Svg(scene, path, 0, 1, "x", "y (away)", "Top-down map (x–y)");
}

std::string SideViewSvg(const Scene& scene, const std::optional<MapPath>& path) {
  return Svg(scene, path, 0, 2, "x", "z (up)", "Side view (x–z)");
}

}  // namespace spatialpin

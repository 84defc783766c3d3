#include "spatialpin/render/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "spatialpin/render/projection.h"
#include "spatialpin/render/raster_triangle.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Share of the light that reaches a face edge-on to the camera, so that such
// faces stay distinguishable from the black background.
constexpr double kAmbient = 0.2;

// Lambert factor of a face under a point light at the camera centre, from its
// homogeneous image vertices (camera frame recovered through K^-1).
double FaceShade(const PinholeCamera& camera, const Eigen::Vector3f& h0, const Eigen::Vector3f& h1,
                 const Eigen::Vector3f& h2) {
  const auto camera_point = [&](const Eigen::Vector3f& h) {
    return Eigen::Vector3d((h.x() - camera.cx * h.z()) / camera.fx, (h.y() - camera.cy * h.z()) / camera.fy, h.z());
  };
  const Eigen::Vector3d p0 = camera_point(h0), p1 = camera_point(h1), p2 = camera_point(h2);
  const Eigen::Vector3d normal = (p1 - p0).cross(p2 - p0);
  const Eigen::Vector3d to_camera = -(p0 + p1 + p2) / 3.0;
  const double norms = normal.norm() * to_camera.norm();
  const double cosine = norms > 0 ? std::abs(normal.dot(to_camera)) / norms : 0.0;
  return kAmbient + (1.0 - kAmbient) * cosine;
}

uint8_t ToByte(double v) { return static_cast<uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); }

}  // namespace

RenderResult Render(const std::vector<RenderItem>& items, const PinholeCamera& camera, const RenderLayers& layers) {
  raster::ValidateRenderCamera(camera, "Render");
  const int width = camera.width, height = camera.height;
  const bool depth_test = layers.depth || layers.ids || layers.color;
  RenderResult result;
  if (layers.mask) result.mask = cv::Mat::zeros(height, width, CV_8U);
  if (layers.ids) result.ids = cv::Mat(height, width, CV_32S, cv::Scalar(-1));
  if (layers.color) result.color = cv::Mat::zeros(height, width, CV_8UC3);
  cv::Mat zbuffer;
  if (depth_test) zbuffer = cv::Mat(height, width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));

  raster::ProjectedMesh projected;
  for (size_t k = 0; k < items.size(); ++k) {
    const RenderItem& item = items[k];
    const std::string what = fmt::format("Render: item {} (id {})", k, item.id);
    if (item.mesh == nullptr) throw Error(what + ": has no mesh");
    const TriangleMesh& mesh = *item.mesh;
    if (mesh.empty()) continue;
    if (!item.color.allFinite()) throw Error(what + ": colour is not finite");
    raster::ProjectMesh(mesh, item.camera_from_object, camera, what, projected);
    const bool vertex_colors = mesh.HasColors();
    const size_t n = mesh.vertices.size();

    for (size_t i = 0; i < mesh.faces.size(); ++i) {
      const Eigen::Vector3i& f = mesh.faces[i];
      if (!raster::FaceInRange(f, n)) raster::ThrowBadFace(what, i, f, n);
      const Eigen::Vector3f& h0 = projected.homogeneous[f[0]];
      const Eigen::Vector3f& h1 = projected.homogeneous[f[1]];
      const Eigen::Vector3f& h2 = projected.homogeneous[f[2]];
      Eigen::Matrix3d face_rgb;  // columns: colour at the face's three vertices, shaded
      if (layers.color) {
        const double shade = FaceShade(camera, h0, h1, h2);
        for (int j = 0; j < 3; ++j)
          face_rgb.col(j) = shade * (vertex_colors ? mesh.vertex_colors[f[j]] : item.color).cast<double>();
      }
      const auto draw = [&](raster::ScreenVertex s0, raster::ScreenVertex s1, raster::ScreenVertex s2,
                            const raster::ClipVertex* clip) {
        const raster::ClipVertex whole[3] = {
            {h0, Eigen::Vector3f::UnitX()}, {h1, Eigen::Vector3f::UnitY()}, {h2, Eigen::Vector3f::UnitZ()}};
        const raster::ClipVertex* v = clip != nullptr ? clip : whole;
        const double inv_z0 = 1.0 / v[0].h.z(), inv_z1 = 1.0 / v[1].h.z(), inv_z2 = 1.0 / v[2].h.z();
        raster::RasterizeTriangle(s0, s1, s2, width, height, [&](int x, int y, int64_t w0, int64_t w1, int64_t w2) {
          if (layers.mask) result.mask.at<uint8_t>(y, x) = 255;
          if (!depth_test) return;
          // 1/z is affine in screen space: weight the vertices by w_i / z_i.
          const double q0 = double(w0) * inv_z0, q1 = double(w1) * inv_z1, q2 = double(w2) * inv_z2;
          const double q = q0 + q1 + q2;
          const float z = static_cast<float>(double(w0 + w1 + w2) / q);
          float& nearest = zbuffer.at<float>(y, x);
          if (!(z < nearest)) return;
          nearest = z;
          if (layers.ids) result.ids.at<int32_t>(y, x) = item.id;
          if (layers.color) {
            const Eigen::Vector3d bary =
                (q0 * v[0].bary.cast<double>() + q1 * v[1].bary.cast<double>() + q2 * v[2].bary.cast<double>()) / q;
            const Eigen::Vector3d rgb = face_rgb * bary;
            result.color.at<cv::Vec3b>(y, x) = cv::Vec3b(ToByte(rgb.z()), ToByte(rgb.y()), ToByte(rgb.x()));
          }
        });
      };
      raster::ForEachFaceTriangle(projected, f[0], f[1], f[2], draw);
    }
  }
  if (layers.depth) {
    const cv::Mat empty = zbuffer == std::numeric_limits<float>::infinity();
    result.depth = zbuffer;
    result.depth.setTo(0, empty);
  }
  return result;
}

}  // namespace spatialpin

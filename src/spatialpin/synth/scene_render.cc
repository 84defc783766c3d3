#include "spatialpin/synth/scene_render.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "spatialpin/synth/synth_random.h"
#include "spatialpin/render/rasterizer.h"

namespace spatialpin::synth {
namespace {

const Eigen::Vector3d kWallRgb(0.78, 0.80, 0.84);
constexpr double kAmbient = 0.3;

// Procedural table colour at world point (x, y): wood-like wavy stripes or a
// two-tone checker, so the plane has texture for matching and for the eye.
Eigen::Vector3d TableColor(const SynthScene& scene, double x, double y) {
  if (scene.checker_table) {
    const double period = 0.08;
    const bool odd = (static_cast<long>(std::floor(x / period)) + static_cast<long>(std::floor(y / period))) & 1;
    return odd ? Eigen::Vector3d(0.82, 0.80, 0.74) : Eigen::Vector3d(0.42, 0.45, 0.50);
  }
  const double grain = y + 0.015 * std::sin(9.0 * x) + 0.004 * std::sin(37.0 * x + 3.0 * y);
  const double ring = 0.5 + 0.5 * std::sin(2 * std::numbers::pi * grain / 0.035);
  return Eigen::Vector3d(0.78, 0.60, 0.40) * (0.8 + 0.2 * ring);
}

cv::Vec3b ToBgr(const Eigen::Vector3d& rgb) {
  const auto byte = [](double v) { return static_cast<uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
  return {byte(rgb.z()), byte(rgb.y()), byte(rgb.x())};
}

}  // namespace

TriangleMesh TableMesh(const SynthScene& scene) {
  const double aspect = static_cast<double>(scene.camera.width) / scene.camera.height;
  const double half = 3 * scene.distance_m * std::max(1.0, aspect);
  const Eigen::Vector2d c = scene.scene_center_xy;
  TriangleMesh m;
  for (int i = 0; i < 4; ++i) {
    const double x = c.x() + ((i & 1) ? half : -half), y = c.y() + ((i & 2) ? half : -half);
    m.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(scene.table_z));
  }
  m.faces = {{0, 1, 3}, {0, 3, 2}};  // facing +z
  return m;
}

TriangleMesh WorldMesh(const SynthObject& object) {
  return object.primitive.mesh.Transformed(Sim3(object.world_from_object));
}

SceneRender RenderScene(const SynthScene& scene) {
  const Sim3 camera_from_world(scene.world_from_camera.Inverse());
  const TriangleMesh table = TableMesh(scene);
  std::vector<RenderItem> items;
  items.push_back({&table, camera_from_world, kTableId, Eigen::Vector3f::Ones()});
  for (const auto& o : scene.objects)
    items.push_back({&o.primitive.mesh, Sim3(scene.world_from_camera.Inverse() * o.world_from_object), o.id, o.color.rgb});
  RenderLayers layers;
  layers.mask = false;
  layers.depth = layers.ids = layers.color = true;
  RenderResult r = Render(items, scene.camera, layers);

  SceneRender out;
  out.depth_m = r.depth;
  out.ids = r.ids;
  out.rgb = r.color;
  const Eigen::Vector3d up_camera = scene.UpCamera();
  for (int v = 0; v < out.rgb.rows; ++v) {
    for (int u = 0; u < out.rgb.cols; ++u) {
      const int id = out.ids.at<int>(v, u);
      if (id == -1) {
        out.rgb.at<cv::Vec3b>(v, u) = ToBgr(kWallRgb);
      } else if (id == kTableId) {
        const Eigen::Vector3d p_camera = scene.camera.BackProject({u, v}, out.depth_m.at<float>(v, u));
        const Eigen::Vector3d p_world = scene.world_from_camera * p_camera;
        const double shade = kAmbient + (1 - kAmbient) * std::abs(up_camera.dot(p_camera.normalized()));
        out.rgb.at<cv::Vec3b>(v, u) = ToBgr(shade * TableColor(scene, p_world.x(), p_world.y()));
      }
    }
  }
  for (size_t k = 0; k < scene.objects.size(); ++k) {
    const SynthObject& o = scene.objects[k];
    out.visible.push_back(out.ids == o.id);  // 255 where equal
    cv::Mat amodal;
    RenderMask(o.primitive.mesh, items[k + 1].camera_from_object, scene.camera, amodal);
    out.amodal.push_back(amodal);
  }
  return out;
}

DegradedLayers Degrade(const SceneRender& exact, const SynthScene& scene, const SynthOptions& options,
                       uint64_t noise_seed) {
  DegradedLayers d;
  d.depth_m = exact.depth_m * scene.depth_scale_factor;
  if (options.depth_noise_rel > 0) {
    SynthRng rng(noise_seed);
    for (int v = 0; v < d.depth_m.rows; ++v) {
      float* row = d.depth_m.ptr<float>(v);
      for (int u = 0; u < d.depth_m.cols; ++u)
        if (row[u] > 0) row[u] = static_cast<float>(std::max(0.0, row[u] * (1 + options.depth_noise_rel * rng.Normal())));
    }
  }
  const auto morph = [&](const cv::Mat& mask) {
    cv::Mat m = mask.clone();
    if (options.mask_erode_px > 0)
      cv::erode(m, m, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * options.mask_erode_px + 1,
                                                                             2 * options.mask_erode_px + 1)));
    if (options.mask_dilate_px > 0)
      cv::dilate(m, m, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * options.mask_dilate_px + 1,
                                                                              2 * options.mask_dilate_px + 1)));
    return m;
  };
  for (const auto& m : exact.visible) d.visible.push_back(morph(m));
  for (const auto& m : exact.amodal) d.amodal.push_back(morph(m));
  return d;
}

}  // namespace spatialpin::synth

#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/synth/synth_scene.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin::synth {

// Id of the table in SceneRender::ids; objects use their own ids, -1 is the
// background (a plain wall beyond the table's far edge, with depth 0 =
// invalid, as a depth sensor reports nothing there).
inline constexpr int kTableId = 1000;

// Exact layers of a scene: nothing degraded yet.
struct SceneRender {
  cv::Mat rgb;                  // CV_8UC3 BGR: shaded objects, textured table, wall
  cv::Mat depth_m;              // CV_32F camera z in metres, 0 on the wall
  cv::Mat ids;                  // CV_32S object id, kTableId, or -1
  std::vector<cv::Mat> visible; // per object (index = id), CV_8U 0/255
  std::vector<cv::Mat> amodal;  // per object alone, CV_8U 0/255
};

// The table: a square of side 6 × distance × max(1, aspect) about the scene
// centre, in world coordinates.
TriangleMesh TableMesh(const SynthScene& scene);
// Each object's canonical mesh placed in the world.
TriangleMesh WorldMesh(const SynthObject& object);

SceneRender RenderScene(const SynthScene& scene);

// The realism knobs applied to copies of the exact layers: depth times the
// scene's depth_scale_factor plus Gaussian noise (std = rel × depth, one
// independent draw per valid pixel from a stream seeded by `noise_seed`), and
// masks eroded then dilated by the given radii (elliptic kernels).
struct DegradedLayers {
  cv::Mat depth_m;
  std::vector<cv::Mat> visible;
  std::vector<cv::Mat> amodal;
};
DegradedLayers Degrade(const SceneRender& exact, const SynthScene& scene, const SynthOptions& options,
                       uint64_t noise_seed);

}  // namespace spatialpin::synth

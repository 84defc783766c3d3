#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// One mesh placed in the camera frame for rendering.
struct RenderItem {
  const TriangleMesh* mesh = nullptr;
  Sim3 camera_from_object;
  int id = 0;                                      // written to the id layer
  Eigen::Vector3f color = Eigen::Vector3f(0.7f, 0.7f, 0.7f);  // RGB in [0,1], used when the mesh has no vertex colours
};

// Which layers to produce; the hot path asks for the mask only.
struct RenderLayers {
  bool mask = true;
  bool depth = false;
  bool ids = false;
  bool color = false;
};

// Rendered layers, each width x height of the camera.
struct RenderResult {
  cv::Mat mask;   // CV_8U, 255 where any item covers the pixel centre, else 0
  cv::Mat depth;  // CV_32F, perpendicular depth (camera z) in metres, 0 where empty
  cv::Mat ids;    // CV_32S, the nearest item's id, -1 where empty
  cv::Mat color;  // CV_8UC3 BGR, flat-shaded (Lambert with a headlight), black where empty
};

// Our own z-buffer rasterizer: it is the hot path of template matching
// (hundreds of small silhouettes per object), where a general renderer or
// OpenGL context costs more than the drawing. Coverage is tested at pixel
// centres (integer coordinates, as the camera model states), with a top-left
// fill rule so shared edges are drawn once. Triangles crossing the near plane
// are clipped.
RenderResult Render(const std::vector<RenderItem>& items, const PinholeCamera& camera,
                    const RenderLayers& layers = {});

// Fast silhouette of one mesh into `mask` (reallocated to the camera size when
// needed, CV_8U 0/255). Reuses the caller's buffer across calls.
void RenderMask(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera,
                cv::Mat& mask);

}  // namespace spatialpin

#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/rigid3.h"
#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// Geometry closer to the camera than this (camera z, metres) is clipped away.
inline constexpr double kRenderNearPlaneM = 1e-3;
// Largest image side the rasterizer accepts (keeps its fixed-point edge
// functions exact in 64-bit integers).
inline constexpr int kRenderMaxImageSide = 8192;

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

// Rendered layers, each width x height of the camera; layers not asked for are
// left empty.
struct RenderResult {
  cv::Mat mask;   // CV_8U, 255 where any item covers the pixel centre, else 0
  cv::Mat depth;  // CV_32F, perpendicular depth (camera z) in metres, 0 where empty
  cv::Mat ids;    // CV_32S, the nearest item's id, -1 where empty
  cv::Mat color;  // CV_8UC3 BGR, flat-shaded (Lambert with a headlight), black where empty
};

// Our own z-buffer rasterizer: it is the hot path of template matching
// (hundreds of small silhouettes per object), where a general renderer or
// OpenGL context costs more than the drawing. Coverage is tested at pixel
// centres (integer coordinates, as the camera model states) against vertices
// snapped to 1/256 pixel, with a top-left fill rule so shared edges are drawn
// once. Triangles crossing the near plane are clipped; back faces are drawn
// (open meshes have no "inside"). Depth and per-vertex colours are
// interpolated perspective-correctly; the shading is per face,
// 0.2 + 0.8 |cos| of the angle between the face normal and the direction from
// the face's centroid to the camera (two-sided, since back faces are drawn).
// Throws spatialpin::Error for an item without a mesh, a face index out of
// range, a non-finite vertex or pose, or an unusable camera.
RenderResult Render(const std::vector<RenderItem>& items, const PinholeCamera& camera,
                    const RenderLayers& layers = {});

// A mesh prepared for many silhouettes of it (template matching). A closed
// mesh (every edge shared by exactly two faces traversing it in opposite
// directions) seen from outside is met by every pixel ray in a front face, so
// RenderMask then skips its back faces: about half the work, the same mask.
// Holds a reference: the mesh must outlive it and not change.
class MaskMesh {
 public:
  explicit MaskMesh(const TriangleMesh& mesh);
  const TriangleMesh& mesh() const { return *mesh_; }
  bool closed() const { return closed_; }

 private:
  const TriangleMesh* mesh_;
  bool closed_;
};

// Fast silhouette of one mesh into `mask` (reallocated to the camera size when
// needed, CV_8U 0/255). Reuses the caller's buffer and its own per-thread
// scratch across calls; equals Render's mask layer for the same mesh and pose.
void RenderMask(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera,
                cv::Mat& mask);
// The same for a prepared mesh; back faces are skipped when it is closed and
// no vertex lies in front of the near plane (the camera may be inside).
void RenderMask(const MaskMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera, cv::Mat& mask);

}  // namespace spatialpin

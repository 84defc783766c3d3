// RenderMask: the template-matching hot path. A silhouette needs no depth
// test, so every face (front or back) is just filled into the mask.

#include "spatialpin/render/projection.h"
#include "spatialpin/render/raster_triangle.h"
#include "spatialpin/render/rasterizer.h"

namespace spatialpin {

void RenderMask(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera,
                cv::Mat& mask) {
  constexpr std::string_view kWhat = "RenderMask";
  raster::ValidateRenderCamera(camera, kWhat);
  mask.create(camera.height, camera.width, CV_8U);  // no-op when the buffer already fits
  mask.setTo(0);
  if (mesh.empty()) return;

  // Per-thread scratch: no allocation once it has grown to the mesh size.
  thread_local raster::ProjectedMesh projected;
  raster::ProjectMesh(mesh, camera_from_object, camera, kWhat, projected);

  uint8_t* const data = mask.data;
  const size_t stride = mask.step;
  const auto fill = [data, stride](int x, int y, int64_t, int64_t, int64_t) { data[y * stride + x] = 255; };
  const auto draw = [&](raster::ScreenVertex a, raster::ScreenVertex b, raster::ScreenVertex c,
                        const raster::ClipVertex*) {
    raster::RasterizeTriangle(a, b, c, camera.width, camera.height, fill);
  };
  const size_t n = mesh.vertices.size();
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const Eigen::Vector3i& f = mesh.faces[i];
    if (!raster::FaceInRange(f, n)) raster::ThrowBadFace(kWhat, i, f, n);
    raster::ForEachFaceTriangle(projected, f[0], f[1], f[2], draw);
  }
}

}  // namespace spatialpin

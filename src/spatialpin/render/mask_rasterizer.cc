// RenderMask: the template-matching hot path. A silhouette needs no depth
// test, so faces are just filled into the mask.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "spatialpin/render/projection.h"
#include "spatialpin/render/raster_triangle.h"
#include "spatialpin/render/rasterizer.h"

namespace spatialpin {
namespace {

constexpr std::string_view kWhat = "RenderMask";

// Faces that cross the near plane or leave the guard band: rare, kept out of
// the hot loop.
[[gnu::noinline]] void FillClippedFace(const raster::ProjectedMesh& projected, const Eigen::Vector3i& f, int width,
                                       int height, uint8_t* data, size_t stride) {
  raster::ForEachFaceTriangle(projected, f[0], f[1], f[2],
                              [&](raster::ScreenVertex a, raster::ScreenVertex b, raster::ScreenVertex c,
                                  const raster::ClipVertex*) {
                                raster::FillTriangleMaskPadded(a, b, c, width, height, data, stride);
                              });
}

void FillMask(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera, bool closed,
              cv::Mat& mask) {
  raster::ValidateRenderCamera(camera, kWhat);
  mask.create(camera.height, camera.width, CV_8U);  // no-op when the buffer already fits
  if (mesh.empty()) {
    mask.setTo(0);
    return;
  }

  // Per-thread scratch: no allocation once it has grown to the mesh size.
  thread_local raster::ProjectedMesh projected;
  raster::ProjectMesh(mesh, camera_from_object, camera, kWhat, projected);
  // A front face's screen area is negative; back faces (positive) are
  // skipped by testing area > 0 against cull_above, else against INT64_MAX.
  const int64_t cull_above = closed && projected.all_beyond_near ? 0 : INT64_MAX;

  const int width = camera.width, height = camera.height;
  // Drawn into a padded scratch image, then copied into the mask.
  thread_local std::vector<uint8_t> padded;
  const size_t stride = width + raster::kMaskPadding;
  padded.assign(stride * (height + raster::kMaskPadding), 0);
  // Plain locals: the byte stores below may alias any memory, so values read
  // through references would be reloaded after every pixel.
  uint8_t* const data = padded.data();
  const raster::ScreenVertex* const screen = projected.screen.data();
  const Eigen::Vector3i* const faces = mesh.faces.data();
  const size_t face_count = mesh.faces.size(), vertex_count = mesh.vertices.size();
  for (size_t i = 0; i < face_count; ++i) {
    const Eigen::Vector3i f = faces[i];
    if (!raster::FaceInRange(f, vertex_count)) raster::ThrowBadFace(kWhat, i, f, vertex_count);
    const raster::ScreenVertex a = screen[f[0]], b = screen[f[1]], c = screen[f[2]];
    if (a.x == raster::kNeedsClipping || b.x == raster::kNeedsClipping || c.x == raster::kNeedsClipping)
      FillClippedFace(projected, f, width, height, data, stride);
    else if (raster::DoubledArea(a, b, c) <= cull_above)
      raster::FillTriangleMaskPadded(a, b, c, width, height, data, stride);
  }
  for (int y = 0; y < height; ++y) std::memcpy(mask.ptr<uint8_t>(y), data + y * stride, width);
}

// Every directed edge (a, b) is matched by exactly one (b, a) and occurs once.
bool IsClosed(const TriangleMesh& mesh) {
  if (mesh.empty()) return false;
  std::vector<uint64_t> edges;
  edges.reserve(mesh.faces.size() * 3);
  const auto key = [](int a, int b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); };
  for (const auto& f : mesh.faces)
    for (int j = 0; j < 3; ++j) edges.push_back(key(f[j], f[(j + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const uint64_t e : edges)
    if (!std::binary_search(edges.begin(), edges.end(), (e << 32) | (e >> 32))) return false;
  return true;
}

}  // namespace

MaskMesh::MaskMesh(const TriangleMesh& mesh) : mesh_(&mesh), closed_(IsClosed(mesh)) {}

void RenderMask(const TriangleMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera,
                cv::Mat& mask) {
  FillMask(mesh, camera_from_object, camera, false, mask);
}

void RenderMask(const MaskMesh& mesh, const Sim3& camera_from_object, const PinholeCamera& camera, cv::Mat& mask) {
  FillMask(mesh.mesh(), camera_from_object, camera, mesh.closed(), mask);
}

}  // namespace spatialpin

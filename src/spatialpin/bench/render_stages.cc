#include <cmath>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/bench/stages.h"
#include "spatialpin/geometry/icosphere.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/render/view_sphere.h"
#include "spatialpin/util/error.h"

namespace spatialpin::bench {
namespace {

// Template matching's workload: silhouettes of one object from every view
// direction of a level-3 icosphere, each view filling the image.
struct MaskViewsInput {
  TriangleMesh mesh;
  PinholeCamera camera;
  std::vector<Sim3> camera_from_object;
  cv::Mat mask;
  size_t covered = 0;  // keeps the work observable
};

std::unique_ptr<MaskViewsInput> MakeMaskViewsInput() {
  auto in = std::make_unique<MaskViewsInput>();
  // An ellipsoid (not a sphere) so that the silhouettes differ between views.
  const Icosphere sphere = MakeIcosphere(4);  // 5120 faces
  const Eigen::Vector3d semi_axes(0.10, 0.06, 0.04);
  for (const auto& v : sphere.vertices) in->mesh.vertices.push_back(v.cwiseProduct(semi_axes).cast<float>());
  in->mesh.faces = sphere.faces;
  in->camera = PinholeCamera::FromVerticalFov(50.0 * M_PI / 180.0, 128, 128);
  const double distance = FillingDistance(semi_axes.maxCoeff(), in->camera);
  for (const auto& direction : IcosphereDirections(3))
    in->camera_from_object.emplace_back(CameraLookingAt(Eigen::Vector3d::Zero(), direction, distance));
  return in;
}

// One stage per RenderMask overload: the prepared closed mesh (back faces
// skipped, what template matching uses) and the plain mesh (every face).
template <class Mesh>
BenchSetup MaskViewsStage(const std::string& name) {
  return [name] {
    std::shared_ptr<MaskViewsInput> in = MakeMaskViewsInput();
    auto mesh = std::make_shared<Mesh>(in->mesh);
    RenderMask(*mesh, in->camera_from_object.front(), in->camera, in->mask);
    if (static_cast<size_t>(cv::countNonZero(in->mask)) < in->mask.total() / 4)
      throw Error("bench " + name + ": the ellipsoid does not fill the view");
    return [in, mesh] {
      for (const Sim3& pose : in->camera_from_object) {
        RenderMask(*mesh, pose, in->camera, in->mask);
        in->covered += in->mask.data[in->mask.total() / 2];
      }
    };
  };
}

}  // namespace

void RegisterRenderBenchStages(BenchRegistry& registry) {
  registry.Register("render.mask_642_views_128px",
                    "RenderMask(MaskMesh) of a closed 5120-face ellipsoid, 642 icosphere views at 128x128, one core",
                    MaskViewsStage<MaskMesh>("render.mask_642_views_128px"));
  registry.Register("render.mask_642_views_128px_all_faces",
                    "the same through RenderMask(TriangleMesh): back faces drawn too",
                    MaskViewsStage<TriangleMesh>("render.mask_642_views_128px_all_faces"));
}

}  // namespace spatialpin::bench

#include "spatialpin/models/registry.h"
#include "spatialpin/models/backends/reconstructors.h"

#include <fmt/format.h>

#include "spatialpin/models/backend_spec.h"
#include "spatialpin/models/backends/http_reconstructor.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

Reconstruction DepthLiftReconstructor::Reconstruct(const ReconstructionInput& input) const {
  DepthLiftOptions lift = options_;
  if (input.support_plane_camera) lift.support_plane_camera = input.support_plane_camera;
  if (!input.visible_mask.empty()) lift.silhouette = input.mask;
  return {DepthLift(input.camera, input.visible_mask.empty() ? input.mask : input.visible_mask, input.depth_m, lift),
          true, "depth-lift"};
}

std::unique_ptr<Reconstructor> MakeReconstructor(const std::string& spec, const DepthLiftOptions& lift,
                                                 const HttpRetryOptions& http) {
  const BackendSpec b = ParseBackendSpec(spec, "--reconstructor", {"auto", "file", "depth-lift"});
  if (b.kind == "auto") return std::make_unique<FileReconstructor>(std::make_unique<DepthLiftReconstructor>(lift));
  if (b.kind == "file") return std::make_unique<FileReconstructor>();
  if (b.kind == "depth-lift") return std::make_unique<DepthLiftReconstructor>(lift);
  if (b.kind == "http") return std::make_unique<HttpReconstructor>(b.url, http);
  throw Error(fmt::format("--reconstructor \"{}\": expected auto, file, depth-lift or http:URL", spec));
}

}  // namespace spatialpin

#pragma once

#include <string>

#include "spatialpin/models/backends/http_transport.h"
#include "spatialpin/models/backends/reconstructors.h"

namespace spatialpin {

// A remote image-to-3D service (One-2-3-45, TripoSR, InstantMesh, ... behind
// a small HTTP wrapper). Protocol (README "Perception backends"):
//   POST <url>   Content-Type: image/png   body: the object's RGBA crop (EncodeObjectCrop)
//   200 OK       body: one mesh, GLB, PLY or OBJ, told apart by its first bytes
// The mesh may be in any unit, position and orientation: the template pose
// search, placement and scale calibration fit it to the mask and depth.
// Connection errors, timeouts, 429 and 5xx are retried with backoff.
class HttpReconstructor : public Reconstructor {
 public:
  HttpReconstructor(std::string url, HttpRetryOptions options = {});
  // "http reconstructor at URL" (credentials removed), for messages.
  std::string Name() const override;
  Reconstruction Reconstruct(const ReconstructionInput& input) const override;

 private:
  std::string url_;
  HttpRetryOptions options_;
};

// The extension (".glb", ".ply", ".obj") a mesh file's bytes start like;
// empty when none.
std::string MeshExtensionOf(const std::string& bytes);

}  // namespace spatialpin

#pragma once

#include <memory>
#include <string>

#include "spatialpin/models/backends/http_transport.h"
#include "spatialpin/models/reconstructor.h"
#include "spatialpin/mesh/depth_lift.h"

namespace spatialpin {

// The depth-lift fallback (mesh/depth_lift.h) as a Reconstructor: the
// visible mask's depth (the occlusion-free mask when only one is known)
// lifted to a closed mesh posed in the camera frame, clipped to the input's
// support plane.
// The frame's own mesh file (PLY, OBJ, glTF/GLB; millimetres detected). When
// the object has none: `fallback` when given, else an error.
class FileReconstructor : public Reconstructor {
 public:
  explicit FileReconstructor(std::unique_ptr<Reconstructor> fallback = nullptr) : fallback_(std::move(fallback)) {}
  std::string Name() const override { return "file"; }
  Reconstruction Reconstruct(const ReconstructionInput& input) const override;

 private:
  std::unique_ptr<Reconstructor> fallback_;
};

// The object cut out as an RGBA PNG: the occlusion-free mask's bounding box
// grown by `margin` of its size on each side (clipped to the image), colour
// from input.bgr, alpha 255 inside the mask and 0 outside.
std::string EncodeObjectCrop(const ReconstructionInput& input, double margin = 0.1);

class DepthLiftReconstructor : public Reconstructor {
 public:
  explicit DepthLiftReconstructor(DepthLiftOptions options = {}) : options_(std::move(options)) {}
  std::string Name() const override { return "depth-lift"; }
  Reconstruction Reconstruct(const ReconstructionInput& input) const override;

 private:
  DepthLiftOptions options_;
};


}  // namespace spatialpin

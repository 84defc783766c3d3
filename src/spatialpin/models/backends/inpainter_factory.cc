#include <fmt/format.h>

#include "spatialpin/models/registry.h"
#include "spatialpin/models/backend_spec.h"
#include "spatialpin/models/backends/model_inpainter.h"
#include "spatialpin/models/backends/opencv_inpainter.h"
#include "spatialpin/models/inpainter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

std::unique_ptr<Inpainter> MakeInpainter(const std::string& spec, const ModelOptions& options) {
  const BackendSpec b = ParseBackendSpec(spec, "--inpainter", {"telea", "ns", "navier-stokes"});
  if (b.kind == "telea") return std::make_unique<OpenCvInpainter>(OpenCvInpainter::Method::kTelea);
  if (b.kind == "ns" || b.kind == "navier-stokes")
    return std::make_unique<OpenCvInpainter>(OpenCvInpainter::Method::kNavierStokes);
  if (b.kind == "onnx" || b.kind == "torchscript" || b.kind == "kserve")
    return std::make_unique<ModelInpainter>(
        MakeModelRunner(spec, "--inpainter", options.card_path, {{"kind", "image"}}, options.kserve, options.threads));
  throw Error(fmt::format("--inpainter \"{}\": expected telea, ns, onnx:MODEL, torchscript:MODEL or kserve:URL#MODEL", spec));
}

}  // namespace spatialpin

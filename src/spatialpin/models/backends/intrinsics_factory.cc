#include <cmath>

#include <fmt/format.h>

#include "spatialpin/models/registry.h"
#include "spatialpin/models/backend_spec.h"
#include "spatialpin/models/backends/exif_intrinsics.h"
#include "spatialpin/models/backends/given_intrinsics.h"
#include "spatialpin/models/backends/model_fov.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

std::unique_ptr<IntrinsicsEstimator> MakeIntrinsicsEstimator(const std::string& spec, const ModelOptions& options) {
  const BackendSpec b = ParseBackendSpec(spec, "--intrinsics");
  if (b.kind == "given") return std::make_unique<GivenIntrinsics>();
  if (b.kind == "fov") return std::make_unique<GivenIntrinsics>(b.value * M_PI / 180);
  if (b.kind == "exif")
    return std::make_unique<ExifIntrinsics>(b.value > 0 ? std::optional<double>(b.value) : std::nullopt);
  if (b.kind == "onnx" || b.kind == "torchscript" || b.kind == "kserve")
    return std::make_unique<ModelFov>(
        MakeModelRunner(spec, "--intrinsics", options.card_path, {{"kind", "fov_v"}, {"units", "deg"}},
                        options.kserve, options.threads));
  throw Error(fmt::format("--intrinsics \"{}\": expected given, fov:DEG, exif[:SENSOR_WIDTH_MM], onnx:PATH, torchscript:PATH or "
                          "kserve:URL#MODEL",
                          spec));
}

}  // namespace spatialpin

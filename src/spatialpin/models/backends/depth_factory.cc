#include <fmt/format.h>

#include "spatialpin/models/registry.h"
#include "spatialpin/models/backend_spec.h"
#include "spatialpin/models/backends/model_depth.h"
#include "spatialpin/models/backends/sensor_depth.h"
#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

std::unique_ptr<DepthEstimator> MakeDepthEstimator(const std::string& spec, const ModelOptions& options) {
  const BackendSpec b = ParseBackendSpec(spec, "--depth");
  if (b.kind == "sensor") return std::make_unique<SensorDepth>();
  if (b.kind == "onnx" || b.kind == "torchscript" || b.kind == "kserve")
    return std::make_unique<ModelDepth>(
        MakeModelRunner(spec, "--depth", options.card_path, {{"kind", "metric_depth"}, {"units", "m"}},
                        options.kserve, options.threads));
  throw Error(fmt::format("--depth \"{}\": expected sensor, onnx:PATH, torchscript:PATH or kserve:URL#MODEL", spec));
}

}  // namespace spatialpin

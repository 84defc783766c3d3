#include <fmt/format.h>

#include "spatialpin/models/registry.h"
#include "spatialpin/models/backend_spec.h"
#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/models/backends/grabcut_segmenter.h"
#include "spatialpin/models/backends/model_segmenter.h"
#include "spatialpin/models/backends/rgbd_segmenter.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

std::unique_ptr<Segmenter> MakeSegmenter(const std::string& spec, const ModelOptions& options) {
  const BackendSpec b = ParseBackendSpec(spec, "--segmenter", {"rgbd", "box-depth", "grabcut"});
  if (b.kind == "rgbd") return std::make_unique<RgbdSegmenter>();
  if (b.kind == "box-depth") return std::make_unique<BoxDepthSegmenter>();
  if (b.kind == "grabcut") return std::make_unique<GrabCutSegmenter>();
  if (b.kind == "onnx" || b.kind == "torchscript" || b.kind == "kserve") {
    auto runner = MakeModelRunner(spec, "--segmenter", options.card_path, {{"kind", "mask"}}, options.kserve, options.threads);
    auto decoder = MakeDecoderRunner(runner->card(), options.threads);
    return std::make_unique<ModelSegmenter>(std::move(runner), std::move(decoder));
  }
  throw Error(fmt::format("--segmenter \"{}\": expected files, rgbd, box-depth, grabcut, onnx:MODEL, torchscript:MODEL or kserve:URL#MODEL", spec));
}

}  // namespace spatialpin

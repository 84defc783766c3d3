#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/models/kserve_client.h"

namespace spatialpin {

// Metric depth for one image, from whichever backend the user chose.
class DepthEstimator {
 public:
  virtual ~DepthEstimator() = default;
  // Backend and model, for messages ("onnx depth model a.onnx").
  virtual std::string Name() const = 0;
  // CV_32F metres, the size of `bgr`, 0 = invalid. `sensor_depth_m` is the
  // frame folder's depth (empty when none); `camera` may be null. Throws
  // spatialpin::Error naming the backend, the model and the problem.
  virtual cv::Mat Estimate(const cv::Mat& bgr, const cv::Mat& sensor_depth_m, const PinholeCamera* camera) const = 0;
};

// How a model backend is reached, beyond its spec.
struct ModelOptions {
  // An ONNX model's card is this when given, else the file beside the model
  // (CardPathFor); a KServe model's card is this when given, else its input
  // size comes from the server's metadata with the default output (metric
  // depth in metres, or vertical FOV in degrees).
  std::string card_path;
  KServeOptions kserve;  // timeouts and retries for kserve: specs
  int threads = 0;       // torchscript: LibTorch's intra-op threads (0: its default, one per core)
};

// `spec` is sensor | onnx:PATH | torchscript:PATH | kserve:URL#MODEL (PATH a model or its .json card). Model backends load (ONNX)
// or query the server's metadata (KServe) here, so a bad model or a server
// that is down fails before any image is processed.
std::unique_ptr<DepthEstimator> MakeDepthEstimator(const std::string& spec, const ModelOptions& options = {});

}  // namespace spatialpin

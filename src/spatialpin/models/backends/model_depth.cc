#include "spatialpin/models/backends/model_depth.h"

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

ModelDepth::ModelDepth(std::unique_ptr<ModelRunner> runner) : runner_(std::move(runner)) {
  if (!runner_->card().IsDepth())
    throw Error(fmt::format("{}: its card's output kind is fov_v, not a depth kind", runner_->Name()));
}

cv::Mat ModelDepth::Estimate(const cv::Mat& bgr, const cv::Mat&, const PinholeCamera*) const {
  const cv::Mat raw = runner_->Run(bgr);
  // Accept 1x1xHxW, 1xHxW or HxW: drop leading unit dimensions, two must remain.
  int first = 0;
  while (raw.dims - first > 2 && raw.size[first] == 1) ++first;
  if (raw.dims - first != 2) {
    std::string shape;
    for (int i = 0; i < raw.dims; ++i) shape += (i ? "x" : "") + std::to_string(raw.size[i]);
    throw Error(fmt::format("{}: output shape {} is not a single depth map (1x1xHxW)", Name(), shape));
  }
  const cv::Mat map(raw.size[first], raw.size[first + 1], CV_32F, const_cast<float*>(raw.ptr<float>()));
  return runner_->card().ToMetricDepth(map, bgr.size());
}

}  // namespace spatialpin

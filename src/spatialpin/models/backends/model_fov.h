#pragma once

#include <memory>

#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/models/intrinsics_estimator.h"

namespace spatialpin {

// Vertical FOV from a model (ONNX or KServe) returning one value;
// f = H / (2 tan(fov_v / 2)).
class ModelFov : public IntrinsicsEstimator {
 public:
  // Throws naming the model when its card's output kind is not fov_v.
  explicit ModelFov(std::unique_ptr<ModelRunner> runner);
  std::string Name() const override { return runner_->Name(); }
  PinholeCamera Estimate(const IntrinsicsInput& input) const override;

 private:
  std::unique_ptr<ModelRunner> runner_;
};

}  // namespace spatialpin

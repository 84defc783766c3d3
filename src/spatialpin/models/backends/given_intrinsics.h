#pragma once

#include <optional>

#include "spatialpin/models/intrinsics_estimator.h"

namespace spatialpin {

// K or FOV the user gave: camera.json's (input.given), or a fixed vertical
// FOV when constructed with one.
class GivenIntrinsics : public IntrinsicsEstimator {
 public:
  explicit GivenIntrinsics(std::optional<double> fov_v_rad = std::nullopt) : fov_v_rad_(fov_v_rad) {}
  std::string Name() const override;
  PinholeCamera Estimate(const IntrinsicsInput& input) const override;

 private:
  std::optional<double> fov_v_rad_;
};

}  // namespace spatialpin

#include <memory>
#include <random>

#include "spatialpin/bench/stages.h"
#include "spatialpin/geometry/obb.h"

namespace spatialpin::bench {

void RegisterGeometryBenchStages(BenchRegistry& registry) {
  registry.Register("geometry.obb_10k_points", "MinimalObb (CGAL optimal box) of 10k points in a rotated box", [] {
    // Uniform points in a 0.3 x 0.2 x 0.1 m box turned off every axis, seed 1.
    auto points = std::make_shared<std::vector<Eigen::Vector3d>>();
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> unit(-0.5, 0.5);
    const Eigen::Matrix3d turn =
        (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    for (int i = 0; i < 10000; ++i)
      points->push_back(turn * Eigen::Vector3d(0.3 * unit(rng), 0.2 * unit(rng), 0.1 * unit(rng)) +
                        Eigen::Vector3d(0.5, 1.0, 0.2));
    auto volume = std::make_shared<double>(0.0);
    return [points, volume] { *volume += MinimalObb(*points, 0).Volume(); };
  });
}

}  // namespace spatialpin::bench

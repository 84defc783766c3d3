#include "spatialpin/geometry/icosphere.h"

#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

TEST(Icosphere, VertexCountsPerLevel) {
  const int expected[] = {12, 42, 162, 642};
  for (int level = 0; level <= 3; ++level) {
    const Icosphere s = MakeIcosphere(level);
    EXPECT_EQ(static_cast<int>(s.vertices.size()), expected[level]) << level;
    EXPECT_EQ(s.faces.size(), 20u << (2 * level)) << level;
  }
}

TEST(Icosphere, UnitVerticesOutwardFaces) {
  const Icosphere s = MakeIcosphere(2);
  for (const auto& v : s.vertices) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  for (const auto& f : s.faces) {
    const Eigen::Vector3d n = (s.vertices[f[1]] - s.vertices[f[0]]).cross(s.vertices[f[2]] - s.vertices[f[0]]);
    EXPECT_GT(n.dot(s.vertices[f[0]] + s.vertices[f[1]] + s.vertices[f[2]]), 0.0);
  }
}

TEST(Icosphere, DirectionsAreSpreadEvenly) {
  // Nearest-neighbour spacing varies little across the sphere: no holes, no clumps.
  const auto dirs = IcosphereDirections(3);
  double worst = 0, tightest = 10;
  for (size_t i = 0; i < dirs.size(); ++i) {
    double best = 10;
    for (size_t j = 0; j < dirs.size(); ++j)
      if (i != j) best = std::min(best, (dirs[i] - dirs[j]).norm());
    worst = std::max(worst, best);
    tightest = std::min(tightest, best);
  }
  EXPECT_LT(worst / tightest, 1.3);
  EXPECT_LT(worst, 0.17);  // ~8 degrees between neighbouring views
}

TEST(Icosphere, RejectsBadLevel) { EXPECT_THROW(MakeIcosphere(-1), Error); }

}  // namespace
}  // namespace spatialpin

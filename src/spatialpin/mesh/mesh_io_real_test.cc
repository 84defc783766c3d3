// Reads real dataset meshes from ../shared/data/real/ (absent in a user's
// clone: the test then skips with a message).
#include <filesystem>

#include <gtest/gtest.h>

#include "spatialpin/mesh/mesh_io.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;

fs::path YcbvDir() { return fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real" / "ycbv-scene50-im629"; }

TEST(MeshIoReal, BopCrackerBoxInMillimetresIsGuessedAndScaled) {
  const fs::path ply = YcbvDir() / "models" / "ycbv_obj_000002_cracker_box_bop.ply";
  if (!fs::exists(ply)) GTEST_SKIP() << ply << " is absent (../shared is not part of a user's clone)";
  const TriangleMesh m = ReadMesh(ply, MeshUnits::kAuto);
  EXPECT_EQ(m.faces.size(), 15728u);  // the header's face count
  // models_info.json of the dataset: min (-35.865, -81.9885, -106.743) mm,
  // size 71.73 x 163.977 x 213.486 mm.
  const auto [lo, hi] = m.Bounds();
  EXPECT_NEAR(lo.x(), -0.035865, 1e-5);
  EXPECT_NEAR(lo.y(), -0.0819885, 1e-5);
  EXPECT_NEAR(lo.z(), -0.106743, 1e-5);
  EXPECT_NEAR(hi.x() - lo.x(), 0.07173, 1e-5);
  EXPECT_NEAR(hi.y() - lo.y(), 0.163977, 1e-5);
  EXPECT_NEAR(hi.z() - lo.z(), 0.213486, 1e-5);
}

TEST(MeshIoReal, ObjInMetresIsLeftInMetres) {
  const fs::path obj = YcbvDir() / "models" / "eleramp_YcbMustardBottle_textured_simple_reoriented.obj";
  if (!fs::exists(obj)) GTEST_SKIP() << obj << " is absent (../shared is not part of a user's clone)";
  const TriangleMesh m = ReadMesh(obj, MeshUnits::kAuto);
  ASSERT_FALSE(m.empty());
  const auto [lo, hi] = m.Bounds();
  // A mustard bottle is about 0.19 m tall (the dataset README's box 0.096 x 0.058 x 0.19 m).
  EXPECT_NEAR((hi - lo).maxCoeff(), 0.19, 0.02);
}

}  // namespace
}  // namespace spatialpin

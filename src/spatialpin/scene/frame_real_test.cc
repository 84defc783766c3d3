// Assembles a frame folder from the real YCB-V frame in ../shared/data/real/
// (absent in a user's clone: the test then skips with a message) and loads it.
#include <algorithm>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "spatialpin/image/camera_json.h"
#include "spatialpin/scene/frame.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;

TEST(FrameReal, YcbvFrameLoadsWithItsDepthScaleAndMasks) {
  const fs::path src = fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real" / "ycbv-scene50-im629";
  if (!fs::exists(src)) GTEST_SKIP() << src << " is absent (../shared is not part of a user's clone)";
  const fs::path dir = fs::temp_directory_path() / "sp_frame_real_ycbv";
  fs::remove_all(dir);
  fs::create_directories(dir / "masks");
  fs::create_directories(dir / "masks_amodal");
  fs::create_directories(dir / "meshes");
  const auto copy = [](const fs::path& from, const fs::path& to) {
    fs::copy_file(from, to);
    fs::permissions(to, fs::perms::owner_read | fs::perms::owner_write);  // shared/ is read-only
  };
  copy(src / "rgb" / "000629.png", dir / "rgb.png");
  copy(src / "depth" / "000629.png", dir / "depth.png");
  copy(src / "derived" / "mask_obj000002_visib.png", dir / "masks" / "obj_2.png");
  copy(src / "derived" / "mask_obj000002_amodal.png", dir / "masks_amodal" / "obj_2.png");
  copy(src / "models" / "ycbv_obj_000002_cracker_box_bop.ply", dir / "meshes" / "obj_2.ply");
  CameraFile camera;
  camera.camera = PinholeCamera::FromK(
      (Eigen::Matrix3d() << 1066.778, 0, 312.9869, 0, 1067.487, 241.3109, 0, 0, 1).finished(), 640, 480);
  camera.depth_scale_m = 0.0001;  // YCB-V: 0.1 mm units
  WriteCameraJson(dir / "camera.json", camera);

  const Frame f = LoadFrame(dir);
  EXPECT_EQ(f.rgb.size(), cv::Size(640, 480));
  ASSERT_TRUE(f.camera);
  EXPECT_DOUBLE_EQ(f.camera->fx, 1066.778);
  ASSERT_EQ(f.objects.size(), 1u);
  EXPECT_EQ(f.objects[0].name, "object 2");
  EXPECT_EQ(f.mesh_paths.at(2), dir / "meshes" / "obj_2.ply");
  const cv::Mat& visible = f.masks.at(2);
  EXPECT_LE(cv::countNonZero(visible), cv::countNonZero(f.amodal_masks.at(2)));

  // The cracker box's centre is 1.028 m away (ground truth) and it is 72 mm
  // deep, so its visible surface sits around 1.0 m: a wrong depth scale would
  // be off by a factor of ten.
  std::vector<float> on_box;
  for (int r = 0; r < visible.rows; ++r)
    for (int c = 0; c < visible.cols; ++c)
      if (visible.at<uchar>(r, c) && f.depth_m.at<float>(r, c) > 0) on_box.push_back(f.depth_m.at<float>(r, c));
  ASSERT_GT(on_box.size(), 1000u);
  std::nth_element(on_box.begin(), on_box.begin() + on_box.size() / 2, on_box.end());
  EXPECT_NEAR(on_box[on_box.size() / 2], 1.0, 0.06);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spatialpin

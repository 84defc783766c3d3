#include "spatialpin/scene/frame.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kW = 40, kH = 30;

class FrameTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("sp_frame_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dir_ = root_ / "frame";
  }
  void TearDown() override { fs::remove_all(root_); }

  // A frame with every part: depth, camera, two objects, visible and amodal
  // masks, and a mesh for object 3 kept outside the folder.
  Frame MakeFrame() {
    Frame f;
    f.rgb.create(kH, kW, CV_8UC3);
    for (int r = 0; r < kH; ++r)
      for (int c = 0; c < kW; ++c) f.rgb.at<cv::Vec3b>(r, c) = cv::Vec3b(c * 6, r * 8, 100);
    f.depth_m.create(kH, kW, CV_32F);
    for (int r = 0; r < kH; ++r)
      for (int c = 0; c < kW; ++c) f.depth_m.at<float>(r, c) = 0.5f + 0.0123f * c + 0.01f * r;
    f.depth_m.at<float>(0, 0) = 0;
    f.camera = PinholeCamera::FromK((Eigen::Matrix3d() << 45.5, 0, 19.25, 0, 46, 14.75, 0, 0, 1).finished(), kW, kH);
    f.objects = {{0, "mug", "a red mug", cv::Rect(2, 3, 10, 8)}, {3, "bowl", "", std::nullopt}};
    for (const int id : {0, 3}) {
      f.masks[id] = cv::Mat::zeros(kH, kW, CV_8U);
      f.amodal_masks[id] = cv::Mat::zeros(kH, kW, CV_8U);
    }
    f.masks[0](cv::Rect(2, 3, 10, 8)).setTo(255);
    f.amodal_masks[0](cv::Rect(2, 3, 12, 9)).setTo(255);
    f.masks[3](cv::Rect(20, 10, 5, 5)).setTo(255);
    f.amodal_masks[3](cv::Rect(20, 10, 5, 5)).setTo(255);
    TriangleMesh tri;
    tri.vertices = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}};
    tri.faces = {{0, 1, 2}};
    WritePly(root_ / "bowl.ply", tri);
    f.mesh_paths[3] = root_ / "bowl.ply";
    return f;
  }

  // Writes a valid frame, lets `spoil` damage it, and expects LoadFrame to
  // fail naming `file` (relative to the frame folder) and `what`.
  template <typename Spoil>
  void ExpectLoadError(Spoil spoil, const fs::path& file, const std::string& what) {
    WriteFrame(MakeFrame(), dir_, 0.001);
    spoil();
    try {
      LoadFrame(dir_);
      FAIL() << "no error; expected one naming " << file;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr((dir_ / file).string()));
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  }

  void WriteText(const fs::path& rel, const std::string& text) { std::ofstream(dir_ / rel) << text; }

  fs::path root_, dir_;
};

TEST_F(FrameTest, WriteThenLoadGivesTheSameFrame) {
  const Frame f = MakeFrame();
  WriteFrame(f, dir_, 0.0001);  // YCB-V's depth unit
  const Frame g = LoadFrame(dir_);

  EXPECT_EQ(g.dir, dir_);
  EXPECT_EQ(cv::norm(g.rgb, f.rgb, cv::NORM_INF), 0);
  ASSERT_EQ(g.depth_m.size(), f.depth_m.size());
  EXPECT_LE(cv::norm(g.depth_m, f.depth_m, cv::NORM_INF), 0.00005 + 1e-6);  // half a 0.1 mm unit
  EXPECT_EQ(g.depth_m.at<float>(0, 0), 0.f);

  ASSERT_TRUE(g.camera);
  EXPECT_DOUBLE_EQ(g.camera->fx, 45.5);
  EXPECT_DOUBLE_EQ(g.camera->fy, 46);
  EXPECT_DOUBLE_EQ(g.camera->cx, 19.25);
  EXPECT_DOUBLE_EQ(g.camera->cy, 14.75);
  EXPECT_EQ(g.camera->width, kW);
  EXPECT_EQ(g.camera->height, kH);

  ASSERT_EQ(g.objects.size(), 2u);
  EXPECT_EQ(g.objects[0].id, 0);
  EXPECT_EQ(g.objects[0].name, "mug");
  EXPECT_EQ(g.objects[0].description, "a red mug");
  ASSERT_TRUE(g.objects[0].box);
  EXPECT_EQ(*g.objects[0].box, cv::Rect(2, 3, 10, 8));
  EXPECT_EQ(g.objects[1].id, 3);
  EXPECT_EQ(g.objects[1].name, "bowl");
  EXPECT_FALSE(g.objects[1].box);

  for (const auto& [want, got] : {std::pair{&f.masks, &g.masks}, std::pair{&f.amodal_masks, &g.amodal_masks}}) {
    ASSERT_EQ(got->size(), 2u);
    for (const auto& [id, mask] : *want) EXPECT_EQ(cv::norm(got->at(id), mask, cv::NORM_INF), 0) << id;
  }
  EXPECT_NE(cv::norm(g.masks.at(0), g.amodal_masks.at(0), cv::NORM_INF), 0);  // the two kinds stay apart

  ASSERT_EQ(g.mesh_paths.size(), 1u);
  EXPECT_EQ(g.mesh_paths.at(3), dir_ / "meshes" / "obj_3.ply");
  EXPECT_EQ(ReadFileBytes(g.mesh_paths.at(3)), ReadFileBytes(root_ / "bowl.ply"));

  for (const auto& e : fs::recursive_directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(FrameTest, RewritingTheSameFrameIsAllowedButForeignFilesAreRefused) {
  Frame f = MakeFrame();
  WriteFrame(f, dir_);
  WriteFrame(f, dir_);
  f.amodal_masks.clear();
  try {
    WriteFrame(f, dir_);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "masks_amodal" / "obj_0.png").string()));
  }
}

TEST_F(FrameTest, DepthScaleWithoutCameraIsRefused) {
  Frame f = MakeFrame();
  f.camera.reset();
  EXPECT_THROW(WriteFrame(f, dir_, 0.0001), Error);
  WriteFrame(f, dir_, 0.001);
  EXPECT_FALSE(LoadFrame(dir_).camera);
  EXPECT_NEAR(LoadFrame(dir_).depth_m.at<float>(5, 5), f.depth_m.at<float>(5, 5), 0.0005 + 1e-6);
}

TEST_F(FrameTest, MaskIdsMissingFromObjectsBecomeUnnamedObjects) {
  WriteFrame(MakeFrame(), dir_);
  cv::Mat extra = cv::Mat::zeros(kH, kW, CV_8U);
  extra(cv::Rect(30, 20, 4, 4)).setTo(1);  // any nonzero value is inside
  cv::imwrite((dir_ / "masks" / "obj_7.png").string(), extra);
  const Frame g = LoadFrame(dir_);
  ASSERT_EQ(g.objects.size(), 3u);
  EXPECT_EQ(g.objects[2].id, 7);
  EXPECT_EQ(g.objects[2].name, "object 7");
  EXPECT_EQ(cv::countNonZero(g.masks.at(7)), 16);
  EXPECT_EQ(g.masks.at(7).at<uchar>(21, 31), 255);
}

TEST_F(FrameTest, IndexMaskWithoutObjectsJson) {
  fs::create_directories(dir_ / "masks");
  cv::imwrite((dir_ / "rgb.png").string(), cv::Mat(kH, kW, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::Mat index = cv::Mat::zeros(kH, kW, CV_8U);
  index(cv::Rect(0, 0, 5, 5)).setTo(3);    // id 2
  index(cv::Rect(10, 10, 2, 3)).setTo(6);  // id 5
  cv::imwrite((dir_ / "masks" / "index.png").string(), index);
  const Frame g = LoadFrame(dir_);
  EXPECT_TRUE(g.depth_m.empty());
  EXPECT_FALSE(g.camera);
  ASSERT_EQ(g.objects.size(), 2u);
  EXPECT_EQ(g.objects[0].id, 2);
  EXPECT_EQ(g.objects[1].name, "object 5");
  EXPECT_EQ(cv::countNonZero(g.masks.at(2)), 25);
  EXPECT_EQ(cv::countNonZero(g.masks.at(5)), 6);
}

TEST_F(FrameTest, MissingRgb) {
  ExpectLoadError([&] { fs::remove(dir_ / "rgb.png"); }, "rgb.png", "missing");
}

TEST_F(FrameTest, CorruptPng) {
  ExpectLoadError([&] { WriteText("rgb.png", "\x89PNG\r\n\x1a\n truncated"); }, "rgb.png", "corrupt");
  ExpectLoadError([&] { WriteText("masks/obj_3.png", "not a png"); }, "masks/obj_3.png", "corrupt");
}

TEST_F(FrameTest, MaskOfWrongSize) {
  ExpectLoadError([&] { cv::imwrite((dir_ / "masks" / "obj_0.png").string(), cv::Mat::zeros(kH, kW + 1, CV_8U)); },
                  "masks/obj_0.png", "41x30 but 40x30");
  ExpectLoadError(
      [&] { cv::imwrite((dir_ / "masks_amodal" / "obj_3.png").string(), cv::Mat::zeros(kH / 2, kW / 2, CV_8U)); },
      "masks_amodal/obj_3.png", "20x15 but 40x30");
}

TEST_F(FrameTest, DepthOfWrongSize) {
  ExpectLoadError(
      [&] { cv::imwrite((dir_ / "depth.png").string(), cv::Mat(kH * 2, kW * 2, CV_16U, cv::Scalar(1000))); },
      "depth.png", "80x60 but 40x30");
}

TEST_F(FrameTest, EightBitDepthPng) {
  ExpectLoadError([&] { cv::imwrite((dir_ / "depth.png").string(), cv::Mat(kH, kW, CV_8U, cv::Scalar(100))); },
                  "depth.png", "16-bit");
}

TEST_F(FrameTest, CameraForAnotherResolution) {
  // K of a 640x480 sensor, declared for this 40x30 image.
  ExpectLoadError(
      [&] { WriteText("camera.json", R"({"K": [[600, 0, 320], [0, 600, 240], [0, 0, 1]], "width": 40, "height": 30})"); },
      "camera.json", "another resolution");
  // A consistent camera for another image size.
  ExpectLoadError([&] { WriteText("camera.json", R"({"fov_v_deg": 60, "width": 640, "height": 480})"); },
                  "camera.json", "640x480");
}

TEST_F(FrameTest, AllNanFloatDepthIsAnError) {
  ExpectLoadError(
      [&] {
        fs::remove(dir_ / "depth.png");
        cv::imwrite((dir_ / "depth.tiff").string(),
                    cv::Mat(kH, kW, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN())));
      },
      "depth.tiff", "no valid depth");
}

TEST_F(FrameTest, NanPixelsInFloatDepthBecomeZero) {
  WriteFrame(MakeFrame(), dir_);
  fs::remove(dir_ / "depth.png");
  cv::Mat d(kH, kW, CV_32F, cv::Scalar(1.25f));
  d.at<float>(4, 7) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(5, 7) = -std::numeric_limits<float>::infinity();
  cv::imwrite((dir_ / "depth.tiff").string(), d);
  const Frame g = LoadFrame(dir_);
  EXPECT_EQ(g.depth_m.at<float>(4, 7), 0.f);
  EXPECT_EQ(g.depth_m.at<float>(5, 7), 0.f);
  EXPECT_EQ(g.depth_m.at<float>(6, 7), 1.25f);
  EXPECT_EQ(cv::countNonZero(g.depth_m), kW * kH - 2);
}

TEST_F(FrameTest, BothDepthFilesAreAmbiguous) {
  ExpectLoadError([&] { cv::imwrite((dir_ / "depth.tiff").string(), cv::Mat(kH, kW, CV_32F, cv::Scalar(1.f))); },
                  "depth.png", "also holds depth.tiff");
}

TEST_F(FrameTest, MalformedObjectsJson) {
  ExpectLoadError([&] { WriteText("objects.json", "[{\"id\": 0,"); }, "objects.json", "not valid JSON");
  ExpectLoadError([&] { WriteText("objects.json", R"({"id": 0})"); }, "objects.json", "must be an array");
  ExpectLoadError([&] { WriteText("objects.json", R"([{"name": "mug"}])"); }, "objects.json", "'[0].id' is missing");
  ExpectLoadError([&] { WriteText("objects.json", R"([{"id": 1}, {"id": 1}])"); }, "objects.json", "repeats id 1");
  ExpectLoadError([&] { WriteText("objects.json", R"([{"id": 1, "box": [1, 2, 3]}])"); }, "objects.json",
                  "'[0].box' must be an array of 4 numbers");
  ExpectLoadError([&] { WriteText("objects.json", R"([{"id": 1, "box": [100, 2, 3, 4]}])"); }, "objects.json",
                  "outside the 40x30 image");
}

TEST_F(FrameTest, MissingFolder) {
  try {
    LoadFrame(root_ / "nowhere");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr((root_ / "nowhere").string()));
  }
}

}  // namespace
}  // namespace spatialpin

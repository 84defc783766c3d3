#include "spatialpin/run/run_input.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "spatialpin/image/camera_json.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using spatialpin::testing::ErrorOf;
using spatialpin::testing::ExpectErrorNaming;
using ::testing::HasSubstr;

class RunInputTest : public spatialpin::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    WriteRgb(dir_ / "photo.jpg", cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 80, 120)));
    cv::Mat depth(48, 64, CV_32F, cv::Scalar(1.5f));
    WriteDepthPng16(dir_ / "d.png", depth, 0.001);
    WriteCameraJson(dir_ / "cam.json", {PinholeCamera::FromVerticalFov(0.9, 64, 48), std::nullopt});
  }
};

TEST_F(RunInputTest, AnImageWithDepthAndCameraBecomesAFrameFolderByteForByte) {
  const RunInput in{dir_ / "photo.jpg", dir_ / "d.png", dir_ / "cam.json"};
  EXPECT_EQ(RunInputFiles(in).size(), 3u);
  WriteRunInputFrame(in, dir_ / "frame");
  EXPECT_EQ(ReadFileBytes(dir_ / "frame" / "rgb.jpg"), ReadFileBytes(dir_ / "photo.jpg"));  // EXIF kept
  const Frame f = LoadFrame(dir_ / "frame");
  EXPECT_EQ(f.rgb.cols, 64);
  ASSERT_TRUE(f.camera.has_value());
  EXPECT_NEAR(f.depth_m.at<float>(10, 10), 1.5f, 1e-6);
}

TEST_F(RunInputTest, AFrameFolderIsCheckedAndCopied) {
  WriteRunInputFrame({dir_ / "photo.jpg", dir_ / "d.png", dir_ / "cam.json"}, dir_ / "frame");
  WriteRunInputFrame({dir_ / "frame", {}, {}}, dir_ / "copy");
  EXPECT_EQ(ReadFileBytes(dir_ / "copy" / "depth.png"), ReadFileBytes(dir_ / "d.png"));
  EXPECT_THAT(ErrorOf([&] { RunInputFiles({dir_ / "frame", dir_ / "d.png", {}}); }),
              HasSubstr("--depth and --camera are for an image input"));
}

TEST_F(RunInputTest, OnlyTheFramesPartsAreCopiedAndSymlinkedFoldersAreNotFollowed) {
  WriteRunInputFrame({dir_ / "photo.jpg", dir_ / "d.png", dir_ / "cam.json"}, dir_ / "frame");
  fs::create_directories(dir_ / "elsewhere" / "deep");
  WriteFileAtomic(dir_ / "elsewhere" / "deep" / "big.bin", std::string(100000, 'x'));
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "frame" / "linked");
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "frame" / "meshes");
  WriteFileAtomic(dir_ / "frame" / "notes.txt", "not a frame part");
  WriteRunInputFrame({dir_ / "frame", {}, {}}, dir_ / "copy");
  EXPECT_FALSE(fs::exists(dir_ / "copy" / "linked"));
  EXPECT_FALSE(fs::exists(dir_ / "copy" / "meshes"));
  EXPECT_FALSE(fs::exists(dir_ / "copy" / "notes.txt"));
  EXPECT_EQ(ReadFileBytes(dir_ / "copy" / "rgb.jpg"), ReadFileBytes(dir_ / "photo.jpg"));
  EXPECT_EQ(LoadFrame(dir_ / "copy").rgb.cols, 64);
}

TEST_F(RunInputTest, CorruptOrMismatchedFilesFailNamingThem) {
  WriteFileAtomic(dir_ / "broken.png", "\x89PNG\r\n\x1a\n garbage");
  ExpectErrorNaming([&] { WriteRunInputFrame({dir_ / "broken.png", {}, {}}, dir_ / "f1"); }, dir_ / "broken.png", "");
  EXPECT_FALSE(fs::exists(dir_ / "f1" / "rgb.png"));
  WriteCameraJson(dir_ / "wide.json", {PinholeCamera::FromVerticalFov(0.9, 128, 48), std::nullopt});
  ExpectErrorNaming([&] { WriteRunInputFrame({dir_ / "photo.jpg", {}, dir_ / "wide.json"}, dir_ / "f2"); },
                    dir_ / "wide.json", "the camera is 128x48");
  ExpectErrorNaming([&] { RunInputFiles({dir_ / "missing.png", {}, {}}); }, dir_ / "missing.png", "no such");
  ExpectErrorNaming([&] { WriteRunInputFrame({dir_ / "photo.jpg", dir_ / "cam.json", {}}, dir_ / "f3"); },
                    dir_ / "cam.json", "depth must be");
}

}  // namespace
}  // namespace spatialpin

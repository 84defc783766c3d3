#include "spatialpin/image/camera_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/temp_dir_test.h"

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class CameraJsonTest : public testing::TempDirTest {
 protected:
  fs::path Write(const std::string& text) {
    std::ofstream(dir_ / "camera.json") << text;
    return dir_ / "camera.json";
  }
  void ExpectError(const std::string& text, const std::string& what) {
    const fs::path p = Write(text);
    try {
      ReadCameraJson(p);
      FAIL() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(p.string()));
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  }
};

TEST_F(CameraJsonTest, ReadsK) {
  const CameraFile f = ReadCameraJson(
      Write(R"({"K": [[1066.778, 0, 312.9869], [0, 1067.487, 241.3109], [0, 0, 1]], "width": 640, "height": 480,
                "depth_scale_m": 0.0001})"));
  EXPECT_DOUBLE_EQ(f.camera.fx, 1066.778);
  EXPECT_DOUBLE_EQ(f.camera.fy, 1067.487);
  EXPECT_DOUBLE_EQ(f.camera.cx, 312.9869);
  EXPECT_DOUBLE_EQ(f.camera.cy, 241.3109);
  EXPECT_EQ(f.camera.width, 640);
  EXPECT_EQ(f.camera.height, 480);
  ASSERT_TRUE(f.depth_scale_m);
  EXPECT_DOUBLE_EQ(*f.depth_scale_m, 0.0001);
}

TEST_F(CameraJsonTest, ReadsVerticalFov) {
  const CameraFile f = ReadCameraJson(Write(R"({"fov_v_deg": 90, "width": 200, "height": 100})"));
  // f = H / (2 tan(45 deg)) = 50, principal point at the centre.
  EXPECT_NEAR(f.camera.fy, 50.0, 1e-9);
  EXPECT_NEAR(f.camera.fx, 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(f.camera.cx, 99.5);
  EXPECT_DOUBLE_EQ(f.camera.cy, 49.5);
  EXPECT_FALSE(f.depth_scale_m);
}

TEST_F(CameraJsonTest, WriteThenReadIsTheSameCamera) {
  CameraFile f;
  f.camera = PinholeCamera::FromK((Eigen::Matrix3d() << 500, 0, 160.25, 0, 510, 119.75, 0, 0, 1).finished(), 320, 240);
  f.depth_scale_m = 0.001;
  WriteCameraJson(dir_ / "camera.json", f);
  const CameraFile back = ReadCameraJson(dir_ / "camera.json");
  EXPECT_DOUBLE_EQ(back.camera.fx, 500);
  EXPECT_DOUBLE_EQ(back.camera.fy, 510);
  EXPECT_DOUBLE_EQ(back.camera.cx, 160.25);
  EXPECT_DOUBLE_EQ(back.camera.cy, 119.75);
  EXPECT_EQ(back.camera.width, 320);
  EXPECT_EQ(back.camera.height, 240);
  EXPECT_DOUBLE_EQ(*back.depth_scale_m, 0.001);
}

TEST_F(CameraJsonTest, ErrorsNameTheFileAndField) {
  ExpectError("{not json", "not valid JSON");
  ExpectError(R"({"fov_v_deg": 60, "height": 10})", "missing \"width\"");
  ExpectError(R"({"fov_v_deg": 60, "width": -3, "height": 10})", "\"width\" must be an integer from 1 to 65536");
  ExpectError(R"({"width": 10, "height": 10})", "needs \"K\" or \"fov_v_deg\"");
  ExpectError(R"({"K": [[1, 0, 0], [0, 1, 0]], "width": 10, "height": 10})", "3x3");
  ExpectError(R"({"K": [[100, 5, 5], [0, 100, 5], [0, 0, 1]], "width": 10, "height": 10})", "skew");
  ExpectError(R"({"K": [[100, 0, 5], [0, -100, 5], [0, 0, 1]], "width": 10, "height": 10})", "focal lengths");
  // K of a 640x480 camera on a 64x48 image.
  ExpectError(R"({"K": [[500, 0, 320], [0, 500, 240], [0, 0, 1]], "width": 64, "height": 48})", "another resolution");
  ExpectError(R"({"K": [[50, 0, 32], [0, 50, 24], [0, 0, 1]], "fov_v_deg": 80, "width": 64, "height": 48})",
              "disagree");
  ExpectError(R"({"fov_v_deg": 60, "width": 10, "height": 10, "depth_scale_m": 0})", "depth_scale_m");
  try {
    ReadCameraJson(dir_ / "missing.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "missing.json").string()));
  }
}

// Hostile values (issue 16): each refused naming the field, none accepted to fail later.
TEST_F(CameraJsonTest, OutOfRangeNumbersAreRefusedNamingTheField) {
  ExpectError(R"({"K": [[1e999, 0, 5], [0, 100, 5], [0, 0, 1]], "width": 10, "height": 10})", "not valid JSON");
  ExpectError(R"({"fov_v_deg": 60, "width": 9999999999, "height": 10})", "\"width\" must be an integer from 1 to 65536");
  ExpectError(R"({"fov_v_deg": 60, "width": 2e9, "height": 10})", "\"width\" must be an integer");
  ExpectError(R"({"fov_v_deg": 1e-300, "width": 10, "height": 10})", "\"fov_v_deg\" must be a number from 0.1 to 179.9");
  ExpectError(R"({"fov_v_deg": 180, "width": 10, "height": 10})", "\"fov_v_deg\" must be a number");
  ExpectError(R"({"fov_v_deg": 60, "width": 10, "height": 10, "depth_scale_m": 1e300})",
              "\"depth_scale_m\" must be a number from 1e-09 to 10");
}

}  // namespace
}  // namespace spatialpin

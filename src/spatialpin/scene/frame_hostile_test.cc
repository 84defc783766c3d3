// Hostile frame folders (issue 16): sizes that once took ~20 GB or wrapped an
// int are refused naming the file, before anything large is allocated.

#include <fstream>

#include <fmt/format.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/scene/frame.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ErrorOf;

class FrameHostile : public testing::TempDirTest {
 protected:
  // A 256x256 frame: rgb only.
  fs::path Frame() {
    const fs::path f = dir_ / "frame";
    fs::create_directories(f / "masks");
    cv::imwrite((f / "rgb.png").string(), cv::Mat(256, 256, CV_8UC3, cv::Scalar(90, 120, 150)));
    return f;
  }
  static void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
};

TEST_F(FrameHostile, A16BitIndexMaskWith65535IdsIsRefusedNamingTheFile) {
  const fs::path f = Frame();
  cv::Mat index(256, 256, CV_16U);
  for (int i = 0; i < 256 * 256; ++i) index.at<uint16_t>(i / 256, i % 256) = static_cast<uint16_t>(i);  // ids 0..65534
  cv::imwrite((f / "masks" / "index.png").string(), index);
  const std::string e = ErrorOf([&] { LoadFrame(f); });
  EXPECT_THAT(e, HasSubstr((f / "masks" / "index.png").string()));
  EXPECT_THAT(e, HasSubstr("holds 65535 object ids; at most 256 objects per frame"));
}

TEST_F(FrameHostile, TooManyObjectsOrMaskFilesAreRefused) {
  const fs::path f = Frame();
  std::string json = "[";
  for (int i = 0; i < 1000; ++i) json += fmt::format("{}{{\"id\": {}, \"box\": [1, 1, 5, 5]}}", i ? "," : "", i);
  Write(f / "objects.json", json + "]");
  EXPECT_THAT(ErrorOf([&] { LoadFrame(f); }), HasSubstr("objects.json: lists 1000 objects; at most 256"));
  fs::remove(f / "objects.json");
  const cv::Mat tiny = cv::Mat::zeros(256, 256, CV_8U);
  for (int i = 0; i < 300; ++i) cv::imwrite((f / "masks" / fmt::format("obj_{}.png", i)).string(), tiny);
  EXPECT_THAT(ErrorOf([&] { LoadFrame(f); }), HasSubstr("holds 300 object masks; at most 256"));
}

TEST_F(FrameHostile, ABoxWiderThanAnIntIsRefusedAsSuch) {
  const fs::path f = Frame();
  Write(f / "objects.json", R"([{"id": 0, "box": [0, 0, 4294967296, 10]}])");
  const std::string e = ErrorOf([&] { LoadFrame(f); });
  EXPECT_THAT(e, HasSubstr("objects.json: field '[0].box' must be [x, y, w, h] in pixels, each within +-1e6"));
  EXPECT_THAT(e, HasSubstr("4294967296"));
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/models/backends/file_masks.h"

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/image/image_io.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

TEST(FileMaskSegmenter, ReadsAFolderAndLooksUpById) {
  const auto dir = std::filesystem::temp_directory_path() / "spatialpin_file_masks_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cv::Mat m = cv::Mat::zeros(20, 30, CV_8UC1);
  m(cv::Rect(2, 3, 5, 4)).setTo(1);
  WriteMask(dir / "obj_7.png", m);
  const FileMaskSegmenter seg = FileMaskSegmenter::FromFolder(dir);
  const cv::Mat bgr = cv::Mat::zeros(20, 30, CV_8UC3);
  SegmentPrompt prompt;
  prompt.object_id = 7;
  const cv::Mat out = seg.Segment(bgr, prompt);
  EXPECT_EQ(cv::countNonZero(out), 20);
  EXPECT_EQ(out.at<uchar>(3, 2), 255);
  prompt.object_id = 8;
  EXPECT_THROW(seg.Segment(bgr, prompt), Error);
  prompt.object_id = 7;
  EXPECT_THROW(seg.Segment(cv::Mat::zeros(10, 10, CV_8UC3), prompt), Error);  // size mismatch
  std::filesystem::remove_all(dir);
  EXPECT_THROW(FileMaskSegmenter::FromFolder(dir), Error);
}

// Issue 16: an id beyond int was an internal std::stoi error; 300 masks were all read.
TEST(FileMaskSegmenter, HostileFolderContentsAreRefusedNamingThem) {
  const auto dir = std::filesystem::temp_directory_path() / ("spatialpin_file_masks_hostile_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const cv::Mat m = cv::Mat::zeros(4, 4, CV_8UC1);
  WriteMask(dir / "obj_99999999999999999999.png", m);
  EXPECT_THAT(testing::ErrorOf([&] { FileMaskSegmenter::FromFolder(dir); }),
              ::testing::HasSubstr("obj_99999999999999999999.png: object id: '99999999999999999999' is not a number in range"));
  std::filesystem::remove(dir / "obj_99999999999999999999.png");
  for (int i = 0; i < 300; ++i) WriteMask(dir / ("obj_" + std::to_string(i) + ".png"), m);
  EXPECT_THAT(testing::ErrorOf([&] { FileMaskSegmenter::FromFolder(dir); }),
              ::testing::HasSubstr("holds 300 object masks; at most 256"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace spatialpin

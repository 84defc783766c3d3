#include "spatialpin/models/backends/file_masks.h"

#include <gtest/gtest.h>

#include "spatialpin/image/image_io.h"
#include "spatialpin/util/error.h"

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

}  // namespace
}  // namespace spatialpin

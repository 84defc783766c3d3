#include "spatialpin/image/image_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"

#include "spatialpin/util/temp_dir_test.h"
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ImageIoTest : public testing::TempDirTest {};

using testing::ExpectErrorNaming;

cv::Mat Gradient(int w, int h) {
  cv::Mat bgr(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) bgr.at<cv::Vec3b>(r, c) = cv::Vec3b(c * 10 % 256, r * 20 % 256, (r + c) % 256);
  return bgr;
}

TEST_F(ImageIoTest, RgbPngRoundTripIsExact) {
  const cv::Mat bgr = Gradient(17, 11);
  WriteRgb(dir_ / "rgb.png", bgr);
  const cv::Mat back = ReadRgb(dir_ / "rgb.png", cv::Size(17, 11));
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0);
}

TEST_F(ImageIoTest, RgbJpegRoundTripIsClose) {
  cv::Mat bgr(32, 32, CV_8UC3, cv::Scalar(40, 120, 200));
  WriteRgb(dir_ / "rgb.jpg", bgr);
  const cv::Mat back = ReadRgb(dir_ / "rgb.jpg");
  ASSERT_EQ(back.size(), bgr.size());
  EXPECT_LE(cv::norm(back, bgr, cv::NORM_INF), 4);
}

TEST_F(ImageIoTest, GreyAndRgbaBecomeBgr) {
  cv::imwrite((dir_ / "grey.png").string(), cv::Mat(4, 5, CV_8U, cv::Scalar(77)));
  const cv::Mat grey = ReadRgb(dir_ / "grey.png");
  ASSERT_EQ(grey.type(), CV_8UC3);
  EXPECT_EQ(grey.at<cv::Vec3b>(2, 3), cv::Vec3b(77, 77, 77));

  cv::imwrite((dir_ / "rgba.png").string(), cv::Mat(4, 5, CV_8UC4, cv::Scalar(1, 2, 3, 0)));
  const cv::Mat rgba = ReadRgb(dir_ / "rgba.png");
  ASSERT_EQ(rgba.type(), CV_8UC3);
  EXPECT_EQ(rgba.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
}

TEST_F(ImageIoTest, RgbErrorsNameTheFile) {
  ExpectErrorNaming([&] { ReadRgb(dir_ / "none.png"); }, dir_ / "none.png", "does not exist");
  std::ofstream(dir_ / "empty.png").close();
  ExpectErrorNaming([&] { ReadRgb(dir_ / "empty.png"); }, dir_ / "empty.png", "empty");
  std::ofstream(dir_ / "junk.png") << "this is not a png";
  ExpectErrorNaming([&] { ReadRgb(dir_ / "junk.png"); }, dir_ / "junk.png", "corrupt");
  WriteRgb(dir_ / "small.png", Gradient(8, 6));
  ExpectErrorNaming([&] { ReadRgb(dir_ / "small.png", cv::Size(16, 12)); }, dir_ / "small.png", "8x6 but 16x12");
}

TEST_F(ImageIoTest, Depth16PngScalesToMetres) {
  cv::Mat units(3, 4, CV_16U, cv::Scalar(0));
  units.at<uint16_t>(1, 2) = 12345;
  units.at<uint16_t>(2, 3) = 65535;
  cv::imwrite((dir_ / "d.png").string(), units);
  const cv::Mat ycbv = ReadDepthPng16(dir_ / "d.png", 0.0001);  // YCB-V's 0.1 mm units
  ASSERT_EQ(ycbv.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(ycbv.at<float>(1, 2), 1.2345f);
  EXPECT_FLOAT_EQ(ycbv.at<float>(2, 3), 6.5535f);
  EXPECT_EQ(ycbv.at<float>(0, 0), 0.f);
  EXPECT_FLOAT_EQ(ReadDepth(dir_ / "d.png", 0.001).at<float>(1, 2), 12.345f);
}

TEST_F(ImageIoTest, Depth16PngWriteRoundsAndRejectsOverflow) {
  cv::Mat d(2, 3, CV_32F, cv::Scalar(0.5f));
  d.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(0, 1) = -1.f;
  d.at<float>(1, 2) = 1.23449f;
  WriteDepthPng16(dir_ / "d.png", d, 0.001);
  const cv::Mat raw = cv::imread((dir_ / "d.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 0);
  EXPECT_EQ(raw.at<uint16_t>(0, 1), 0);
  EXPECT_EQ(raw.at<uint16_t>(1, 0), 500);
  EXPECT_EQ(raw.at<uint16_t>(1, 2), 1234);
  d.at<float>(1, 1) = 70.f;  // 70000 mm does not fit 16 bits
  ExpectErrorNaming([&] { WriteDepthPng16(dir_ / "far.png", d, 0.001); }, dir_ / "far.png", "exceeds the 16-bit range");
  EXPECT_FALSE(fs::exists(dir_ / "far.png"));
}

TEST_F(ImageIoTest, DepthPngWrongBitDepthIsAnError) {
  cv::imwrite((dir_ / "d8.png").string(), cv::Mat(3, 3, CV_8U, cv::Scalar(9)));
  ExpectErrorNaming([&] { ReadDepthPng16(dir_ / "d8.png", 0.001); }, dir_ / "d8.png", "16-bit single-channel, got 8-bit 1-channel");
  cv::imwrite((dir_ / "d3.png").string(), cv::Mat(3, 3, CV_16UC3, cv::Scalar(9, 9, 9)));
  ExpectErrorNaming([&] { ReadDepthPng16(dir_ / "d3.png", 0.001); }, dir_ / "d3.png", "16-bit 3-channel");
  ExpectErrorNaming([&] { ReadDepth(dir_ / "d.exr", 0.001); }, dir_ / "d.exr", "16-bit .png or a float32 .tiff");
}

TEST_F(ImageIoTest, FloatTiffRoundTripAndInvalidBecomesZero) {
  cv::Mat d(4, 5, CV_32F, cv::Scalar(0.75f));
  d.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(1, 1) = std::numeric_limits<float>::infinity();
  d.at<float>(2, 2) = -0.3f;
  d.at<float>(3, 4) = 1.0625f;
  // Write the raw values (with NaN, inf, negative) the way another tool would.
  cv::imwrite((dir_ / "depth.tiff").string(), d);
  const cv::Mat back = ReadDepth(dir_ / "depth.tiff", 0.001, cv::Size(5, 4));
  ASSERT_EQ(back.type(), CV_32FC1);
  EXPECT_EQ(back.at<float>(0, 0), 0.f);
  EXPECT_EQ(back.at<float>(1, 1), 0.f);
  EXPECT_EQ(back.at<float>(2, 2), 0.f);
  EXPECT_EQ(back.at<float>(3, 4), 1.0625f);
  EXPECT_EQ(back.at<float>(0, 1), 0.75f);

  WriteDepthTiff(dir_ / "ours.tiff", d);
  const cv::Mat ours = ReadDepthTiff(dir_ / "ours.tiff");
  EXPECT_EQ(cv::norm(ours, back, cv::NORM_INF), 0);

  cv::imwrite((dir_ / "int.tiff").string(), cv::Mat(2, 2, CV_16U, cv::Scalar(3)));
  ExpectErrorNaming([&] { ReadDepthTiff(dir_ / "int.tiff"); }, dir_ / "int.tiff", "float32 single-channel");
}

TEST_F(ImageIoTest, MaskAnyNonzeroIsInside) {
  cv::Mat m(5, 6, CV_8U, cv::Scalar(0));
  m.at<uchar>(1, 1) = 1;
  m.at<uchar>(2, 3) = 200;
  cv::imwrite((dir_ / "m.png").string(), m);
  const cv::Mat back = ReadMask(dir_ / "m.png", cv::Size(6, 5));
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(back.at<uchar>(1, 1), 255);
  EXPECT_EQ(back.at<uchar>(2, 3), 255);
  EXPECT_EQ(cv::countNonZero(back), 2);

  cv::Mat colour(5, 6, CV_8UC3, cv::Scalar(0, 0, 0));
  colour.at<cv::Vec3b>(4, 5) = cv::Vec3b(0, 0, 9);
  cv::imwrite((dir_ / "c.png").string(), colour);
  const cv::Mat from_colour = ReadMask(dir_ / "c.png");
  EXPECT_EQ(from_colour.at<uchar>(4, 5), 255);
  EXPECT_EQ(cv::countNonZero(from_colour), 1);

  WriteMask(dir_ / "w.png", m);
  EXPECT_EQ(cv::norm(ReadMask(dir_ / "w.png"), back, cv::NORM_INF), 0);
  ExpectErrorNaming([&] { ReadMask(dir_ / "m.png", cv::Size(7, 5)); }, dir_ / "m.png", "6x5 but 7x5");
}

TEST_F(ImageIoTest, IndexImageSplitsIntoMasksById) {
  cv::Mat index(4, 4, CV_16U, cv::Scalar(0));
  index(cv::Rect(0, 0, 2, 2)).setTo(1);    // id 0
  index(cv::Rect(2, 2, 2, 1)).setTo(301);  // id 300 needs 16 bits
  cv::imwrite((dir_ / "index.png").string(), index);
  const auto masks = ReadIndexMasks(dir_ / "index.png", cv::Size(4, 4));
  ASSERT_EQ(masks.size(), 2u);
  EXPECT_EQ(cv::countNonZero(masks.at(0)), 4);
  EXPECT_EQ(masks.at(0).at<uchar>(1, 1), 255);
  EXPECT_EQ(cv::countNonZero(masks.at(300)), 2);
  EXPECT_EQ(masks.at(300).at<uchar>(2, 3), 255);

  cv::imwrite((dir_ / "rgb_index.png").string(), cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 1, 1)));
  ExpectErrorNaming([&] { ReadIndexMasks(dir_ / "rgb_index.png"); }, dir_ / "rgb_index.png", "single-channel");
}

TEST_F(ImageIoTest, AtomicWriteLeavesNoTempFiles) {
  WriteRgb(dir_ / "a.png", Gradient(3, 3));
  WriteRgb(dir_ / "a.png", Gradient(4, 4));  // replaces
  EXPECT_EQ(ReadRgb(dir_ / "a.png").cols, 4);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/models/backends/opencv_inpainter.h"

#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// A smooth horizontal ramp: a good inpainter continues it through the hole.
cv::Mat Ramp() {
  cv::Mat bgr(120, 200, CV_8UC3);
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(u / 2 + 20, 100, 200 - u / 2);
  }
  return bgr;
}

class OpenCvInpainterTest : public ::testing::TestWithParam<OpenCvInpainter::Method> {};

TEST_P(OpenCvInpainterTest, ContinuesARampAndKeepsTheRest) {
  const cv::Mat truth = Ramp();
  cv::Mat damaged = truth.clone();
  cv::Mat mask = cv::Mat::zeros(truth.size(), CV_8UC1);
  const cv::Rect hole(80, 40, 30, 30);
  mask(hole).setTo(255);
  damaged(hole).setTo(cv::Scalar(255, 255, 255));
  const cv::Mat out = OpenCvInpainter(GetParam(), 3).Inpaint(damaged, mask);
  cv::Mat diff;
  cv::absdiff(out, damaged, diff);
  diff.setTo(cv::Scalar::all(0), mask);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);  // unchanged outside the hole
  cv::absdiff(out(hole), truth(hole), diff);
  const cv::Scalar mae = cv::mean(diff);
  for (int c = 0; c < 3; ++c) EXPECT_LT(mae[c], 4.0) << "channel " << c;
}

INSTANTIATE_TEST_SUITE_P(Methods, OpenCvInpainterTest,
                         ::testing::Values(OpenCvInpainter::Method::kTelea, OpenCvInpainter::Method::kNavierStokes));

TEST(OpenCvInpainter, BadInputThrows) {
  EXPECT_THROW(OpenCvInpainter(OpenCvInpainter::Method::kTelea, 0), Error);
  const cv::Mat bgr = Ramp();
  EXPECT_THROW(OpenCvInpainter().Inpaint(bgr, cv::Mat::zeros(10, 10, CV_8UC1)), Error);
  cv::Mat grey;
  cv::extractChannel(bgr, grey, 0);
  EXPECT_THROW(OpenCvInpainter().Inpaint(grey, cv::Mat::zeros(grey.size(), CV_8UC1)), Error);
}

}  // namespace
}  // namespace spatialpin

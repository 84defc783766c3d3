#include "spatialpin/models/backends/grabcut_segmenter.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/models/backends/fronto_test_scene.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// A red disc on a noisy grey-green background.
struct DiscImage {
  cv::Mat bgr = cv::Mat(200, 240, CV_8UC3);
  cv::Mat truth = cv::Mat::zeros(200, 240, CV_8UC1);
  DiscImage() {
    cv::RNG rng(7);
    rng.fill(bgr, cv::RNG::NORMAL, cv::Scalar(90, 130, 100), cv::Scalar(15, 15, 15));
    cv::circle(bgr, {120, 100}, 50, cv::Scalar(30, 30, 210), cv::FILLED);
    cv::circle(truth, {120, 100}, 50, cv::Scalar(255), cv::FILLED);
  }
};

TEST(GrabCutSegmenter, SegmentsTheDiscFromItsBox) {
  DiscImage d;
  SegmentPrompt prompt;
  prompt.box = cv::Rect(60, 40, 121, 121);
  const cv::Mat mask = GrabCutSegmenter().Segment(d.bgr, prompt);
  EXPECT_GT(testing::MaskIoU(mask, d.truth), 0.95);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 60, 200))), 0);  // outside the box is background
}

TEST(GrabCutSegmenter, DeterministicForOneSeed) {
  DiscImage d;
  SegmentPrompt prompt;
  prompt.box = cv::Rect(60, 40, 121, 121);
  const GrabCutSegmenter g(3, 11);
  EXPECT_EQ(cv::countNonZero(g.Segment(d.bgr, prompt) != g.Segment(d.bgr, prompt)), 0);
}

TEST(GrabCutSegmenter, BadBoxesThrow) {
  DiscImage d;
  SegmentPrompt prompt;
  EXPECT_THROW(GrabCutSegmenter().Segment(d.bgr, prompt), Error);
  prompt.box = cv::Rect(0, 0, 240, 200);
  EXPECT_THROW(GrabCutSegmenter().Segment(d.bgr, prompt), Error);
  prompt.box = cv::Rect(500, 500, 10, 10);
  EXPECT_THROW(GrabCutSegmenter().Segment(d.bgr, prompt), Error);
}

}  // namespace
}  // namespace spatialpin

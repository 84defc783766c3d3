#include "spatialpin/image/mask_shape.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace spatialpin {
namespace {

cv::Mat Rect(int w, int h, int x, int y, cv::Size size = {200, 200}) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  cv::rectangle(m, cv::Rect(x, y, w, h), 255, cv::FILLED);
  return m;
}

TEST(MaskShape, IdenticalShapesHaveZeroLoss) {
  const MaskShape a = DescribeMask(Rect(60, 30, 10, 10));
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(TemplateLoss(a, a, {}), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(SquareIou(a, a), 1.0);
}

TEST(MaskShape, InvariantToTranslationAndScale) {
  const MaskShape a = DescribeMask(Rect(60, 30, 10, 10));
  const MaskShape b = DescribeMask(Rect(120, 60, 50, 90));
  EXPECT_LT(TemplateLoss(a, b, {}), 0.02);
  EXPECT_NEAR(a.aspect, 2.0, 1e-12);
}

TEST(MaskShape, AreaTermSeesTheFillOfTheBox) {
  // A rectangle fills its box; a triangle fills half of it.
  cv::Mat tri = cv::Mat::zeros(200, 200, CV_8U);
  std::vector<cv::Point> pts = {{10, 10}, {110, 10}, {10, 110}};
  cv::fillConvexPoly(tri, pts, 255);
  const MaskShape r = DescribeMask(Rect(100, 100, 10, 10));
  const MaskShape t = DescribeMask(tri);
  EXPECT_NEAR(r.area_fill, 1.0, 0.02);
  EXPECT_NEAR(t.area_fill, 0.5, 0.03);
  TemplateLossWeights area_only{1.0, 0.0, 0.0};
  EXPECT_NEAR(TemplateLoss(r, t, area_only), 0.5, 0.04);
}

TEST(MaskShape, IouTermSeesTheAspectRatio) {
  // Hu moments and the stretched crop cannot tell a 2:1 from a 4:1 bar's fill; the square crop can.
  const MaskShape a = DescribeMask(Rect(80, 40, 10, 10));
  const MaskShape b = DescribeMask(Rect(160, 40, 10, 10));
  // In their square crops the bars fill bands of height 1/2 and 1/4: IoU 0.25 / 0.5.
  EXPECT_NEAR(SquareIou(a, b), 0.5, 0.05);
  EXPECT_GT(TemplateLoss(a, b, {}), 0.4);
}

TEST(MaskShape, TinyMaskIsInvalid) {
  cv::Mat m = cv::Mat::zeros(50, 50, CV_8U);
  m.at<uint8_t>(3, 3) = 255;
  EXPECT_FALSE(DescribeMask(m).valid);
  EXPECT_FALSE(DescribeMask(cv::Mat::zeros(50, 50, CV_8U)).valid);
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/models/backends/box_depth_segmenter.h"

#include <gtest/gtest.h>

#include "spatialpin/models/backends/fronto_test_scene.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using testing::FrontoScene;
using testing::MaskIoU;

TEST(FitSupportPlane, FindsTheWallOutsideTheBoxes) {
  FrontoScene s;
  const Plane p = FitSupportPlane(s.depth_m, s.camera, {s.object, s.occluder});
  EXPECT_NEAR(std::abs(p.normal.z()), 1.0, 1e-6);
  EXPECT_NEAR(p.SignedDistance({0, 0, 2.0}), 0.0, 1e-6);
  EXPECT_GT(p.SignedDistance(Eigen::Vector3d::Zero()), 0.0);  // normal toward the camera
}

TEST(BoxDepthSegmenter, VisibleMaskOfTheOccludedObject) {
  FrontoScene s;
  SegmentPrompt prompt;
  prompt.box = s.object;
  prompt.depth_m = s.depth_m;
  prompt.camera = s.camera;
  const cv::Mat mask = BoxDepthSegmenter().Segment(s.bgr, prompt);  // plane fitted outside the box
  EXPECT_GT(MaskIoU(mask, s.object_visible), 0.99);
  EXPECT_EQ(cv::countNonZero(mask & s.occluder_mask), 0);
}

TEST(BoxDepthSegmenter, OccluderWithinItsBox) {
  FrontoScene s;
  SegmentPrompt prompt;
  prompt.box = s.occluder;
  prompt.depth_m = s.depth_m;
  prompt.camera = s.camera;
  prompt.support_plane = Plane{{0, 0, -1}, 2.0};
  EXPECT_GT(MaskIoU(BoxDepthSegmenter().Segment(s.bgr, prompt), s.occluder_mask), 0.99);
}

// A post in front splits the object in two and crosses its whole box: the
// post continues beyond the box, so it is not the object; both halves are.
TEST(BoxDepthSegmenter, SplitObjectBehindAPostThatLeavesTheBox) {
  FrontoScene s;
  s.depth_m(s.occluder).setTo(2.0f);  // no other occluder
  s.depth_m(s.occluder & s.object).setTo(1.5f);
  const cv::Rect post(120, 40, 30, 120);
  s.depth_m(post).setTo(1.0f);
  cv::Mat post_mask = cv::Mat::zeros(s.bgr.size(), CV_8UC1);
  post_mask(post).setTo(255);
  const cv::Mat visible = s.object_amodal & ~post_mask;
  SegmentPrompt prompt;
  prompt.box = s.object;
  prompt.depth_m = s.depth_m;
  prompt.camera = s.camera;
  prompt.support_plane = Plane{{0, 0, -1}, 2.0};
  const cv::Mat mask = BoxDepthSegmenter().Segment(s.bgr, prompt);
  EXPECT_GT(MaskIoU(mask, visible), 0.99);
  EXPECT_EQ(cv::countNonZero(mask & post_mask), 0);
}

TEST(BoxDepthSegmenter, NothingAboveThePlaneIsEmpty) {
  FrontoScene s;
  SegmentPrompt prompt;
  prompt.box = cv::Rect(250, 150, 40, 40);  // only wall
  prompt.depth_m = s.depth_m;
  prompt.camera = s.camera;
  prompt.support_plane = Plane{{0, 0, -1}, 2.0};
  EXPECT_EQ(cv::countNonZero(BoxDepthSegmenter().Segment(s.bgr, prompt)), 0);
}

TEST(BoxDepthSegmenter, MissingPromptPartsThrow) {
  FrontoScene s;
  SegmentPrompt prompt;
  prompt.depth_m = s.depth_m;
  prompt.camera = s.camera;
  EXPECT_THROW(BoxDepthSegmenter().Segment(s.bgr, prompt), Error);  // no box
  prompt.box = s.object;
  prompt.depth_m = cv::Mat();
  EXPECT_THROW(BoxDepthSegmenter().Segment(s.bgr, prompt), Error);  // no depth
}

}  // namespace
}  // namespace spatialpin

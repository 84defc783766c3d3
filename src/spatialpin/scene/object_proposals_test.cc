#include "spatialpin/scene/object_proposals.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/models/backends/tabletop_test_scene.h"
#include "spatialpin/models/backends/fronto_test_scene.h"

namespace spatialpin {
namespace {

using testing::MaskIoU;
using testing::TabletopScene;

// Two boxes apart, one on a magazine, and the magazine itself.
TabletopScene Scene() {
  TabletopScene s;
  s.items.push_back({{-0.10, 0.08, 0.08}, {0.07, 0.06, 0.16}, cv::Scalar(30, 30, 200)});
  s.items.push_back({{0.08, 0.02, 0.058}, {0.06, 0.06, 0.10}, cv::Scalar(40, 180, 40)});
  s.items.push_back({{0.08, 0.02, 0.004}, {0.20, 0.18, 0.008}, cv::Scalar(180, 120, 60)});
  s.Render();
  return s;
}

TEST(ProposeObjects, FindsTheObjectsStandingOnThePlaneNotTheFlatClutter) {
  const TabletopScene s = Scene();
  const std::vector<ObjectProposal> p = ProposeObjects(s.bgr, s.depth_m, s.camera);
  ASSERT_EQ(p.size(), 2u);
  // Numbered left to right.
  EXPECT_GT(MaskIoU(p[0].mask, s.Mask(0)), 0.95);
  EXPECT_GT(MaskIoU(p[1].mask, s.Mask(1)), 0.95);
  // Its box has a margin around the mask, as a user's loose box would.
  EXPECT_EQ(p[0].box | cv::boundingRect(p[0].mask), p[0].box);
  EXPECT_GT(p[0].box.area(), cv::boundingRect(p[0].mask).area());
  EXPECT_NEAR(p[0].top_m, 0.16, 0.01);
}

TEST(ProposeObjects, AnEmptyTableHasNone) {
  TabletopScene s;
  s.Render();
  EXPECT_TRUE(ProposeObjects(s.bgr, s.depth_m, s.camera).empty());
}

// A low bench: a wide top on four thin legs. Its lowest points are the legs'
// feet, a small share of its pixels; furniture on legs (a bed, a dresser)
// stands on the floor the same way.
TEST(ProposeObjects, FindsAnObjectOnThinLegs) {
  TabletopScene s;
  const cv::Scalar wood(40, 60, 120);
  s.items.push_back({{0.0, 0.05, 0.12}, {0.44, 0.30, 0.04}, wood});
  for (double x : {-0.21, 0.21})
    for (double y : {-0.09, 0.19}) s.items.push_back({{x, y, 0.05}, {0.012, 0.012, 0.10}, wood});
  s.Render();
  cv::Mat legs = cv::Mat::zeros(s.ids.size(), CV_8U);
  for (int i = 1; i <= 4; ++i) legs |= s.Mask(i);
  const std::vector<ObjectProposal> p = ProposeObjects(s.bgr, s.depth_m, s.camera);
  ASSERT_EQ(p.size(), 1u);
  const cv::Mat truth = s.Mask(0) | legs;
  EXPECT_GT(cv::countNonZero(p[0].mask & truth), 0.95 * cv::countNonZero(truth));
  EXPECT_GT(MaskIoU(p[0].mask, truth), 0.8);  // the colour band takes in some of the table between the legs
}

// A low table on the floor with two boxes on it, the floor seen around it:
// the floor is the lowest plane facing up, the table's top a shelf. The boxes
// are objects of their own, and the table keeps its top.
TEST(ProposeObjects, FindsWhatStandsOnATableAndTheTableOnTheFloor) {
  TabletopScene s;
  s.items.push_back({{0.0, 0.12, 0.10}, {0.60, 0.40, 0.20}, cv::Scalar(60, 90, 140)});
  s.items.push_back({{-0.15, 0.12, 0.25}, {0.06, 0.06, 0.10}, cv::Scalar(30, 30, 200)});
  s.items.push_back({{0.15, 0.14, 0.24}, {0.07, 0.05, 0.08}, cv::Scalar(40, 180, 40)});
  s.Render();
  const std::vector<ObjectProposal> p = ProposeObjects(s.bgr, s.depth_m, s.camera);
  ASSERT_EQ(p.size(), 3u);
  // Numbered left to right by their boxes' centres: red box, table, green box.
  const cv::Mat boxes = s.Mask(1) | s.Mask(2);
  EXPECT_GT(MaskIoU(p[1].mask, s.Mask(0)), 0.95);
  EXPECT_EQ(cv::countNonZero(p[1].mask & boxes), 0);  // the table takes nothing of what stands on it
  for (const auto& [k, item] : {std::pair{0, 1}, std::pair{2, 2}}) {
    EXPECT_EQ(cv::countNonZero(p[k].mask & s.Mask(0)), 0) << k;
    // The colour band trims the boxes' edges a little.
    EXPECT_GT(cv::countNonZero(p[k].mask & s.Mask(item)), 0.75 * cv::countNonZero(s.Mask(item))) << k;
  }
  EXPECT_NEAR(p[0].top_m, 0.30, 0.01);  // heights are above the floor
}

TEST(DrawNumberedMarks, OutlinesAndNumbersEachRegion) {
  const TabletopScene s = Scene();
  const cv::Mat marked = DrawNumberedMarks(s.bgr, {s.Mask(0), s.Mask(1)});
  ASSERT_EQ(marked.size(), s.bgr.size());
  cv::Mat diff, changed;
  cv::absdiff(marked, s.bgr, diff);
  cv::cvtColor(diff, changed, cv::COLOR_BGR2GRAY);
  // The label (black box, white digits) sits inside each region.
  for (int i : {0, 1}) EXPECT_GT(cv::countNonZero((changed > 0) & s.Mask(i)), 20) << i;
}

TEST(AdoptProposals, ObjectsGetIdsBoxesAndNames) {
  const TabletopScene s = Scene();
  Frame f;
  f.rgb = s.bgr;
  f.depth_m = s.depth_m;
  f.camera = s.camera;
  f.objects = {{0, "red box", "a tall red box", std::nullopt}};
  ASSERT_TRUE(NeedsObjectProposals(f, false));
  EXPECT_FALSE(NeedsObjectProposals(f, true));  // a detector finds the boxes
  AdoptProposals(f, ProposeObjects(s.bgr, s.depth_m, s.camera), {"red box"});
  ASSERT_EQ(f.objects.size(), 2u);
  EXPECT_EQ(f.objects[0].name, "red box");
  EXPECT_EQ(f.objects[0].description, "a tall red box");
  EXPECT_EQ(f.objects[1].name, "object 1");
  EXPECT_TRUE(f.objects[1].box.has_value());
  EXPECT_TRUE(f.masks.empty());  // the segmenter makes them from the boxes
  EXPECT_FALSE(NeedsObjectProposals(f, false));
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/models/backends/rgbd_segmenter.h"

#include <gtest/gtest.h>

#include "spatialpin/models/backends/grabcut_segmenter.h"
#include "spatialpin/models/backends/tabletop_test_scene.h"
#include "spatialpin/models/backends/fronto_test_scene.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using testing::MaskIoU;
using testing::TabletopScene;

// A tall box, a wide box in front of its right part (occluding it), a
// magazine lying under both, and a small unannotated box beside them.
TabletopScene Clutter() {
  TabletopScene s;
  s.items.push_back({{-0.05, 0.10, 0.10}, {0.08, 0.06, 0.20}, cv::Scalar(30, 30, 200)});     // 0 tall box
  s.items.push_back({{0.04, 0.00, 0.05}, {0.10, 0.05, 0.10}, cv::Scalar(40, 180, 40)});      // 1 in front, right
  s.items.push_back({{0.00, 0.05, 0.004}, {0.30, 0.25, 0.008}, cv::Scalar(180, 120, 60)});   // 2 magazine
  s.items.push_back({{0.15, 0.12, 0.03}, {0.04, 0.04, 0.06}, cv::Scalar(200, 200, 40)});     // 3 unannotated
  s.Render();
  return s;
}

SegmentPrompt PromptFor(const TabletopScene& s, int id, const cv::Rect& box,
                        const std::vector<std::pair<int, cv::Rect>>& others) {
  SegmentPrompt p;
  p.object_id = id;
  p.box = box;
  p.depth_m = s.depth_m;
  p.camera = s.camera;
  p.other_boxes = others;
  return p;
}

TEST(RgbdSegmenter, LooseOverlappingBoxesGiveEachObjectItsVisiblePixels) {
  const TabletopScene s = Clutter();
  const cv::Rect a = TabletopScene::Grown(s.Box(0), 0.3), b = TabletopScene::Grown(s.Box(1), 0.3);
  ASSERT_GT((a & b).area(), 0);  // the boxes overlap
  const RgbdSegmenter seg;
  const cv::Mat ma = seg.Segment(s.bgr, PromptFor(s, 0, a, {{1, b}}));
  const cv::Mat mb = seg.Segment(s.bgr, PromptFor(s, 1, b, {{0, a}}));
  EXPECT_GT(MaskIoU(ma, s.Mask(0)), 0.95);
  EXPECT_GT(MaskIoU(mb, s.Mask(1)), 0.95);
  EXPECT_EQ(cv::countNonZero(ma & mb), 0);           // each pixel to one object
  EXPECT_EQ(cv::countNonZero(ma & s.Mask(2)), 0);    // the magazine is background
}

TEST(RgbdSegmenter, TouchingObjectsShareTheirContestedPixelsBySurface) {
  // Two boxes side by side, touching at one depth: one depth component.
  TabletopScene s;
  s.items.push_back({{-0.04, 0.05, 0.06}, {0.08, 0.08, 0.12}, cv::Scalar(30, 30, 200)});
  s.items.push_back({{0.04, 0.05, 0.06}, {0.08, 0.08, 0.12}, cv::Scalar(200, 60, 30)});
  s.Render();
  const cv::Rect a = TabletopScene::Grown(s.Box(0), 0.4), b = TabletopScene::Grown(s.Box(1), 0.4);
  const JointMasks j = SegmentBoxesJointly(
      s.bgr, AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {a, b}), {{0, a}, {1, b}});
  ASSERT_EQ(j.errors[0], "");
  ASSERT_EQ(j.errors[1], "");
  EXPECT_GT(MaskIoU(j.masks[0], s.Mask(0)), 0.9);
  EXPECT_GT(MaskIoU(j.masks[1], s.Mask(1)), 0.9);
}

TEST(RgbdSegmenter, FlatClutterIsBackground) {
  const TabletopScene s = Clutter();
  const SupportAnalysis a = AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {});
  const cv::Mat magazine = s.Mask(2);
  EXPECT_LT(cv::countNonZero(a.foreground & magazine), 0.02 * cv::countNonZero(magazine));
  EXPECT_GT(cv::countNonZero(a.foreground & s.Mask(0)), 0.95 * cv::countNonZero(s.Mask(0)));
  // A box around the magazine alone holds nothing that stands on the plane.
  const cv::Rect on_magazine(s.Box(2).x + 2, s.Box(2).br().y - 12, 20, 10);
  EXPECT_EQ(cv::countNonZero(s.ids(on_magazine) != 2), 0);
  try {
    RgbdSegmenter().Segment(s.bgr, PromptFor(s, 7, on_magazine, {}));
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("object 7: nothing in its box"), std::string::npos) << e.what();
  }
}

TEST(RgbdSegmenter, BadBoxesFailAloneWithTrueReasons) {
  TabletopScene s = Clutter();
  const cv::Rect a = s.Box(0), b = s.Box(1);
  const cv::Rect outside(400, 300, 20, 20);
  const cv::Rect same_as_a(a.x + 1, a.y, a.width, a.height);
  // Object 4's box holds pixels without depth only.
  const cv::Rect no_depth = s.Box(3);
  s.depth_m(no_depth).setTo(0.0f);
  const JointMasks j = SegmentBoxesJointly(s.bgr, AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {a, b}),
                                           {{0, a}, {1, b}, {2, outside}, {3, same_as_a}, {4, no_depth}});
  EXPECT_NE(j.errors[2].find("lies outside the 320x240 image"), std::string::npos) << j.errors[2];
  EXPECT_NE(j.errors[3].find("coincides with object 0's box"), std::string::npos) << j.errors[3];
  EXPECT_NE(j.errors[4].find("has valid depth"), std::string::npos) << j.errors[4];
  EXPECT_EQ(j.errors[0], "");
  EXPECT_EQ(j.errors[1], "");
  EXPECT_GT(MaskIoU(j.masks[0], s.Mask(0)), 0.95);
  EXPECT_GT(MaskIoU(j.masks[1], s.Mask(1)), 0.95);
}

TEST(RgbdSegmenter, NeedsBoxDepthAndCamera) {
  const TabletopScene s = Clutter();
  SegmentPrompt p;
  EXPECT_THROW(RgbdSegmenter().Segment(s.bgr, p), Error);
  p.box = s.Box(0);
  EXPECT_THROW(RgbdSegmenter().Segment(s.bgr, p), Error);
}

TEST(GrabCutSegmenter, SeededFromDepthWhenThereIsDepth) {
  const TabletopScene s = Clutter();
  const cv::Rect a = TabletopScene::Grown(s.Box(0), 0.3), b = TabletopScene::Grown(s.Box(1), 0.3);
  const cv::Mat m = GrabCutSegmenter().Segment(s.bgr, PromptFor(s, 0, a, {{1, b}}));
  EXPECT_GT(MaskIoU(m, s.Mask(0)), 0.9);
  // Without a depth seed, the reason is the seed's.
  try {
    GrabCutSegmenter().Segment(s.bgr, PromptFor(s, 5, cv::Rect(500, 10, 30, 30), {}));
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lies outside the 320x240 image"), std::string::npos) << e.what();
  }
}

// A room's wall behind the table: it stands on the support plane like an
// object, but nothing lies behind it. A box pushed against it stays an
// object of its own; a cabinet in front of the wall (as large and as
// vertical a face, with the wall showing behind it) stays too.
TEST(AnalyzeSupport, AWallIsBackgroundButAFrontWithTheWallBehindIsNot) {
  TabletopScene s;
  s.items.push_back({{0.0, 0.60, 0.75}, {4.0, 0.02, 1.5}, cv::Scalar(200, 200, 200)});   // 0 wall
  s.items.push_back({{-0.20, 0.54, 0.10}, {0.10, 0.10, 0.20}, cv::Scalar(30, 30, 200)});  // 1 box against it
  s.items.push_back({{0.25, 0.35, 0.25}, {0.40, 0.20, 0.50}, cv::Scalar(40, 120, 160)});  // 2 cabinet
  s.Render();
  const SupportAnalysis a = AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {});
  const cv::Mat wall = s.ids == 0, box = s.ids == 1, cabinet = s.ids == 2;
  ASSERT_GT(cv::countNonZero(wall), int(0.15 * s.ids.total()));  // the upper part of the image
  EXPECT_LT(cv::countNonZero(a.foreground & wall), 0.02 * cv::countNonZero(wall));
  EXPECT_GT(cv::countNonZero(a.foreground & box), 0.8 * cv::countNonZero(box));
  EXPECT_GT(cv::countNonZero(a.foreground & cabinet), 0.9 * cv::countNonZero(cabinet));
}

// One object in two pieces at different depths, like a bed's footboard and
// headboard with the mattress too low to join them: the box takes both, as
// the second piece lies within half the box's width behind the first.
TEST(RgbdSegmenter, APieceBehindTheFirstWithinTheBoxIsTheSameObject) {
  TabletopScene s;
  s.items.push_back({{0.0, 0.00, 0.05}, {0.50, 0.02, 0.10}, cv::Scalar(30, 60, 120)});  // 0 footboard
  s.items.push_back({{0.0, 0.20, 0.15}, {0.50, 0.02, 0.30}, cv::Scalar(30, 60, 120)});  // 1 headboard
  s.Render();
  const cv::Rect box = cv::boundingRect((s.ids == 0) | (s.ids == 1));
  const SupportAnalysis a = AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {box});
  const JointMasks j = SegmentBoxesJointly(s.bgr, a, {{0, box}});
  ASSERT_EQ(j.errors[0], "");
  for (int piece : {0, 1})
    EXPECT_GT(cv::countNonZero(j.masks[0] & (s.ids == piece)), 0.8 * cv::countNonZero(s.ids == piece)) << piece;
}

// A bed seen from its foot: footboard, then ever higher parts further back
// (a mattress, pillows, a headboard), each hiding the next one's foot. The
// last lies beyond half the box's width behind the footboard, but each part
// follows on from the one before in the image with a small step in depth,
// so it is the bed's. The same last part floating above the others, with a
// gap in the image, is not.
TEST(RgbdSegmenter, PiecesThatFollowOnReachFurtherBackThanOnesThatDoNot) {
  for (const bool touching : {true, false}) {
    TabletopScene s;
    s.items.push_back({{0.0, 0.00, 0.08}, {0.40, 0.02, 0.16}, cv::Scalar(30, 60, 120)});   // 0 footboard
    s.items.push_back({{0.0, 0.18, 0.105}, {0.40, 0.02, 0.21}, cv::Scalar(30, 60, 120)});  // 1
    s.items.push_back({{0.0, 0.36, 0.13}, {0.40, 0.02, 0.26}, cv::Scalar(30, 60, 120)});   // 2
    if (touching)
      s.items.push_back({{0.0, 0.54, 0.155}, {0.40, 0.02, 0.31}, cv::Scalar(30, 60, 120)});  // 3 standing
    else
      s.items.push_back({{0.0, 0.54, 0.32}, {0.40, 0.02, 0.10}, cv::Scalar(30, 60, 120)});   // 3 floating
    s.Render();
    const cv::Rect box = cv::boundingRect(s.ids >= 0);
    const SupportAnalysis a = AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {box});
    const JointMasks j = SegmentBoxesJointly(s.bgr, a, {{0, box}});
    ASSERT_EQ(j.errors[0], "");
    for (int piece : {0, 1, 2})
      EXPECT_GT(cv::countNonZero(j.masks[0] & (s.ids == piece)), 0.8 * cv::countNonZero(s.ids == piece)) << piece;
    const int last_px = cv::countNonZero(j.masks[0] & (s.ids == 3)), last_all = cv::countNonZero(s.ids == 3);
    ASSERT_GT(last_all, 200);
    if (touching)
      EXPECT_GT(last_px, 0.8 * last_all);
    else
      EXPECT_LT(last_px, 0.05 * last_all);
  }
}

// A night stand behind a bed's foot, its box inside the bed's box: no pixel
// is the night stand's alone. Its surface comes in two pieces (a depth hole
// parts them, as on dark wood far away); it gets both, not only the one
// nearest its box centre, and the bed gets neither.
TEST(RgbdSegmenter, AnObjectWhoseBoxIsInsideAnothersGetsAllItsPieces) {
  TabletopScene s;
  s.items.push_back({{0.0, 0.00, 0.05}, {0.50, 0.10, 0.10}, cv::Scalar(30, 60, 120)});   // 0 bed's foot
  s.items.push_back({{0.09, 0.18, 0.07}, {0.05, 0.05, 0.14}, cv::Scalar(40, 40, 90)});   // 1 night stand, left
  s.items.push_back({{0.17, 0.18, 0.07}, {0.05, 0.05, 0.14}, cv::Scalar(40, 40, 90)});   // 2 night stand, right
  s.Render();
  const cv::Rect bed = TabletopScene::Grown(cv::boundingRect(s.ids >= 0), 0.1);
  const cv::Rect stand = cv::boundingRect((s.ids == 1) | (s.ids == 2));
  ASSERT_EQ(stand & bed, stand);
  const JointMasks j =
      SegmentBoxesJointly(s.bgr, AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {bed, stand}), {{0, bed}, {1, stand}});
  ASSERT_EQ(j.errors[0], "");
  ASSERT_EQ(j.errors[1], "");
  EXPECT_GT(MaskIoU(j.masks[0], s.Mask(0)), 0.9);
  for (int piece : {1, 2}) {
    const int all = cv::countNonZero(s.ids == piece);
    ASSERT_GT(all, 100) << piece;
    EXPECT_GT(cv::countNonZero(j.masks[1] & (s.ids == piece)), 0.7 * all) << piece;
    EXPECT_LT(cv::countNonZero(j.masks[0] & (s.ids == piece)), 0.05 * all) << piece;
  }
}

// A night stand mostly hidden behind the bed's foot, its box (the projection
// of its 3D box) reaching down behind the foot, its dark face returning depth
// only in small patches: within its box the foot scores best. The night stand
// is what lies behind the foot, and the foot stays the bed's.
TEST(RgbdSegmenter, ABoxInsideAnothersIsNotTheOuterObjectInFrontOfIt) {
  TabletopScene s;
  s.items.push_back({{0.15, 0.00, 0.10}, {0.16, 0.10, 0.20}, cv::Scalar(30, 60, 120)});   // 0 bed's foot
  s.items.push_back({{0.15, 0.20, 0.11}, {0.08, 0.05, 0.22}, cv::Scalar(40, 40, 90)});   // 1 night stand
  s.Render();
  TabletopScene alone;  // the night stand alone: its whole projection
  alone.items.push_back(s.items[1]);
  alone.Render();
  for (int v = 0; v < s.depth_m.rows; ++v)
    for (int u = 0; u < s.depth_m.cols; ++u)
      if (s.ids.at<int>(v, u) == 1 && (u % 8 == 0 || v % 8 == 0)) s.depth_m.at<float>(v, u) = 0;
  const cv::Rect bed = TabletopScene::Grown(cv::boundingRect(s.ids >= 0), 0.1);
  const cv::Rect stand = cv::boundingRect(alone.ids == 0);
  ASSERT_EQ(stand & bed, stand);
  ASSERT_GT(cv::countNonZero(s.Mask(0)(stand)), cv::countNonZero(s.Mask(1)));  // the foot fills more of the box
  RgbdOptions depth_only;  // colour would move the edges of patches this small
  depth_only.refine_band_px = 0;
  const JointMasks j = SegmentBoxesJointly(
      s.bgr, AnalyzeSupport(s.depth_m, s.camera, std::nullopt, {bed, stand}, depth_only), {{0, bed}, {1, stand}}, depth_only);
  ASSERT_EQ(j.errors[0], "");
  ASSERT_EQ(j.errors[1], "");
  EXPECT_GT(cv::countNonZero(j.masks[1] & s.Mask(1)), 0.6 * cv::countNonZero(s.Mask(1)));
  EXPECT_LT(cv::countNonZero(j.masks[1] & s.Mask(0)), 0.05 * cv::countNonZero(j.masks[1]));
  EXPECT_GT(MaskIoU(j.masks[0], s.Mask(0)), 0.9);
}

}  // namespace
}  // namespace spatialpin

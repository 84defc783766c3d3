// The rgbd segmenter, depth-lift's completion and the proposals on the real
// YCB-V frame in ../shared/data/real/ (absent in a user's clone: the tests
// then skip with a message). Thresholds sit a little under the figures of the
// README's "Real RGB-D perception" tables, so a regression fails them.
#include <filesystem>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/eval/real/perception_eval.h"
#include "spatialpin/eval/real/ycbv_import.h"
#include "spatialpin/eval/segmentation_eval/segmentation_eval.h"
#include "spatialpin/models/backends/rgbd_segmenter.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Ycbv() { return fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real" / "ycbv-scene50-im629"; }

cv::Rect Grown(const cv::Rect& r) {
  const int dx = int(std::lround(0.075 * r.width)), dy = int(std::lround(0.075 * r.height));
  return cv::Rect(r.x - dx, r.y - dy, r.width + 2 * dx, r.height + 2 * dy) & cv::Rect(0, 0, 640, 480);
}

TEST(PerceptionReal, RgbdSegmentsTheYcbvObjectsFromLooseBoxes) {
  if (!fs::exists(Ycbv())) GTEST_SKIP() << Ycbv() << " is absent (../shared is not part of a user's clone)";
  const Frame f = real::ImportYcbv(Ycbv()).at(0).frame;
  const std::vector<BoxPrompt> boxes{{2, Grown(cv::boundingRect(f.masks.at(2)))},
                                     {5, Grown(cv::boundingRect(f.masks.at(5)))},
                                     {15, Grown(cv::Rect(64, 204, 267, 151))}};  // the drill's dataset box
  std::vector<cv::Rect> exclude;
  for (const BoxPrompt& b : boxes) exclude.push_back(b.box);
  const JointMasks j = SegmentBoxesJointly(f.rgb, AnalyzeSupport(f.depth_m, *f.camera, std::nullopt, exclude), boxes);
  for (const std::string& e : j.errors) EXPECT_EQ(e, "");
  // The cracker box's rendered visible truth: its exact model's silhouette
  // minus the mustard bottle in front of it.
  const cv::Mat cracker = f.amodal_masks.at(2) & ~f.amodal_masks.at(5);
  EXPECT_GT(MaskIoU(j.masks[0], cracker), 0.89);
  EXPECT_GT(MaskIoU(j.masks[1], f.masks.at(5)), 0.82);
  EXPECT_EQ(cv::countNonZero(j.masks[0] & j.masks[1]), 0);
}

TEST(PerceptionReal, ProposalsFindBothAnnotatedObjectsWithoutBoxes) {
  if (!fs::exists(Ycbv())) GTEST_SKIP() << Ycbv() << " is absent (../shared is not part of a user's clone)";
  const std::string table = real::YcbvProposalTable(Ycbv());
  for (const char* object : {"| cracker box |", "| mustard bottle |"}) {
    const std::size_t row = table.find(object);
    ASSERT_NE(row, std::string::npos) << table;
    EXPECT_THAT(table.substr(row, table.find('\n', row) - row), HasSubstr("| yes |")) << table;
  }
}

// The size median (the row's last cell) of depth-lift from rgbd masks on
// loose boxes with the default completion.
TEST(PerceptionReal, DepthLiftFromLooseBoxesMeasuresSizesWithin10Percent) {
  if (!fs::exists(Ycbv())) GTEST_SKIP() << Ycbv() << " is absent (../shared is not part of a user's clone)";
  const std::string table = real::YcbvLiftTable(Ycbv());
  const std::size_t row = table.find("| rgbd, loose (+15 %) | supported |");
  ASSERT_NE(row, std::string::npos) << table;
  const std::string line = table.substr(row, table.find('\n', row) - row);
  const std::size_t last = line.rfind('|', line.size() - 2);
  EXPECT_LT(std::stod(line.substr(last + 1)), 9.0) << table;
}

// SUN RGB-D from the 3D boxes' projections: the share of sizes and
// distances within [0.75x, 1.33x] (the row's last cell).
TEST(PerceptionReal, SunrgbdSizesAndDistancesFromBoxes) {
  const fs::path sun = Ycbv().parent_path() / "sunrgbd-4frames";
  if (!fs::exists(sun)) GTEST_SKIP() << sun << " is absent (../shared is not part of a user's clone)";
  const fs::path marks = fs::path(::testing::TempDir()) / "sun_masks";
  fs::remove_all(marks);
  fs::create_directories(marks);
  const std::string table = real::SunrgbdTable(sun, marks);
  const std::size_t row = table.find("| 3D-box projections, rgbd |");
  ASSERT_NE(row, std::string::npos) << table;
  const std::string line = table.substr(row, table.find('\n', row) - row);
  const std::size_t last = line.rfind('|', line.size() - 2);
  EXPECT_GT(std::stod(line.substr(last + 1)), 70.0) << table;
  // A row per annotated object and source, and each frame's marks image.
  std::size_t rows = 0;
  for (std::size_t at = table.find("\n| 3D-box projections | sunrgbd_"); at != std::string::npos;
       at = table.find("\n| 3D-box projections | sunrgbd_", at + 1))
    ++rows;
  EXPECT_EQ(rows, 17u) << table;
  for (const char* frame : {"sunrgbd_000001", "sunrgbd_000004"})
    for (const char* source : {"boxes", "proposals"})
      EXPECT_TRUE(fs::exists(marks / fmt::format("{}_{}.png", frame, source))) << frame << " " << source;
}

}  // namespace
}  // namespace spatialpin

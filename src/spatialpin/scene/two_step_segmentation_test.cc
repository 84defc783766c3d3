#include "spatialpin/scene/two_step_segmentation.h"

#include <gtest/gtest.h>

#include "spatialpin/image/image_io.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/models/backends/opencv_inpainter.h"
#include "spatialpin/models/backends/fronto_test_scene.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using testing::FrontoScene;
using testing::MaskIoU;

TwoStepInput InputOf(const FrontoScene& s) {
  TwoStepInput in;
  in.bgr = s.bgr;
  in.depth_m = s.depth_m;
  in.camera = s.camera;
  in.objects = {{0, "a red box", s.object}, {1, "a blue box", s.occluder}};
  return in;
}

TEST(TwoStepSegmentation, RecoversPartOfTheHiddenRegion) {
  const FrontoScene s;
  const TwoStepResult r = SegmentOcclusionFree(InputOf(s), BoxDepthSegmenter(), OpenCvInpainter());
  ASSERT_EQ(r.objects.size(), 2u);
  const ObjectSegmentation& obj = r.objects[0];
  EXPECT_GT(MaskIoU(obj.occluded_mask, s.object_visible), 0.99);
  // The occluder is removed, the object kept.
  EXPECT_EQ(cv::countNonZero(obj.inpaint_mask & s.occluder_mask), s.occluder.area());
  EXPECT_EQ(cv::countNonZero(obj.inpaint_mask & obj.occluded_mask), 0);
  EXPECT_TRUE(obj.second_box.contains(s.occluder.br() - cv::Point(1, 1)));
  const double one_step = MaskIoU(obj.occluded_mask, s.object_amodal);
  const double two_step = MaskIoU(obj.occlusion_free_mask, s.object_amodal);
  EXPECT_GT(two_step, one_step + 0.03);  // diffusion recovers about half of the hidden part
  // The occluder is whole already.
  EXPECT_GT(MaskIoU(r.objects[1].occlusion_free_mask, s.occluder_mask), 0.99);
  // Background depth behind the removed objects is the support plane's.
  ASSERT_TRUE(r.support_plane);
  EXPECT_NEAR(r.background_depth_m.at<float>(s.object.y + 5, s.object.x + 5), 2.0f, 1e-4);
  EXPECT_NEAR(r.background_depth_m.at<float>(s.occluder.y + 5, s.occluder.x + 5), 2.0f, 1e-4);
}

// A segmenter that finds nothing for one object.
class FailsFor : public Segmenter {
 public:
  explicit FailsFor(int id) : id_(id) {}
  std::string Name() const override { return "fails-for"; }
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& p) const override {
    if (p.object_id == id_) throw Error("detector: nothing matches '" + p.description + "'");
    return inner_.Segment(bgr, p);
  }

 private:
  int id_;
  BoxDepthSegmenter inner_;
};

TEST(TwoStepSegmentation, AnObjectWithoutAMaskFailsAlone) {
  const FrontoScene s;
  const TwoStepResult r = SegmentOcclusionFree(InputOf(s), FailsFor(1), OpenCvInpainter());
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_NE(r.objects[1].error.find("nothing matches 'a blue box'"), std::string::npos);
  EXPECT_EQ(cv::countNonZero(r.objects[1].occlusion_free_mask), 0);
  EXPECT_TRUE(r.objects[0].error.empty());
  EXPECT_GT(MaskIoU(r.objects[0].occluded_mask, s.object_visible), 0.99);
}

TEST(TwoStepSegmentation, WritesEveryStep) {
  const FrontoScene s;
  const TwoStepResult r = SegmentOcclusionFree(InputOf(s), BoxDepthSegmenter(), OpenCvInpainter());
  const auto dir = std::filesystem::temp_directory_path() / "spatialpin_two_step_test";
  std::filesystem::remove_all(dir);
  WriteTwoStepOutputs(r, dir);
  for (const char* f : {"occluded/obj_0.png", "inpaint_masks/obj_1.png", "inpainted/obj_0.png",
                        "inpainted_depth/obj_0.png", "occlusion_free/obj_1.png", "background.png",
                        "background_mask.png", "background_depth.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  EXPECT_EQ(cv::countNonZero(ReadMask(dir / "occlusion_free/obj_0.png") != r.objects[0].occlusion_free_mask), 0);
  std::filesystem::remove_all(dir);
}

TEST(TwoStepSegmentation, BadInputThrows) {
  const FrontoScene s;
  TwoStepInput in = InputOf(s);
  in.camera.reset();
  EXPECT_THROW(SegmentOcclusionFree(in, BoxDepthSegmenter(), OpenCvInpainter()), Error);
  in = InputOf(s);
  in.objects.clear();
  EXPECT_THROW(SegmentOcclusionFree(in, BoxDepthSegmenter(), OpenCvInpainter()), Error);
}

// Near the horizon the filled floor lies kilometres away (SUN RGB-D frame 1:
// 52,670 m behind a bed): the view PNG gets no depth there, and the scene
// is not lost to a 16-bit range error.
TEST(TwoStepSegmentation, WritesAFarFloorAsNoDepth) {
  const FrontoScene s;
  TwoStepResult r = SegmentOcclusionFree(InputOf(s), BoxDepthSegmenter(), OpenCvInpainter());
  r.objects[0].inpainted_depth_m.at<float>(0, 0) = 52670.0f;
  r.background_depth_m.at<float>(0, 0) = 52670.0f;
  const auto dir = std::filesystem::temp_directory_path() / "spatialpin_two_step_far_test";
  std::filesystem::remove_all(dir);
  WriteTwoStepOutputs(r, dir);
  const std::pair<const char*, cv::Mat> written[] = {{"inpainted_depth/obj_0.png", r.objects[0].inpainted_depth_m},
                                                     {"background_depth.png", r.background_depth_m}};
  for (const auto& [f, source] : written) {
    const cv::Mat d = ReadDepthPng16(dir / f, 0.001);
    EXPECT_EQ(d.at<float>(0, 0), 0.0f) << f;
    EXPECT_NEAR(d.at<float>(d.rows / 2, d.cols / 2), source.at<float>(d.rows / 2, d.cols / 2), 0.001) << f;
  }
  std::filesystem::remove_all(dir);
}

// Behind a removed object the floor continues, unless its ray meets the
// floor beyond the wall that is seen all around the hole: there the depth
// is unknown (0), not the floor far behind the wall, which would make the
// wall look like a dresser's front with the room behind it.
TEST(TwoStepSegmentation, PlaneFillStopsAtTheWallAroundTheHole) {
  const PinholeCamera camera{500, 500, 320, 240, 640, 480};
  const Plane floor{{0, -1, 0}, 1.2};  // 1.2 m below the camera, normal up
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(3.0f));  // a wall 3 m away
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const double y = (v - 240) / 500.0;  // ray's y at z = 1
      if (y > 0 && 1.2 / y < 3.0) depth.at<float>(v, u) = float(1.2 / y);  // the floor in front of the wall
    }
  cv::Mat mask = cv::Mat::zeros(depth.size(), CV_8U);
  mask(cv::Rect(300, 250, 40, 30)).setTo(255);  // on the wall, low: its floor ray goes on to 20-60 m
  mask(cv::Rect(300, 440, 40, 30)).setTo(255);  // on the floor
  const cv::Mat filled = PlaneFillDepth(depth, mask, camera, floor);
  EXPECT_EQ(filled.at<float>(265, 320), 0.0f);
  EXPECT_NEAR(filled.at<float>(455, 320), 1.2 / (215 / 500.0), 1e-4);
  EXPECT_EQ(filled.at<float>(100, 100), 3.0f);  // outside the mask, untouched
}

}  // namespace
}  // namespace spatialpin

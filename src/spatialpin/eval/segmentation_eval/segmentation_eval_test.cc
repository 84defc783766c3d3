#include "spatialpin/eval/segmentation_eval/segmentation_eval.h"

#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/models/backends/grabcut_segmenter.h"
#include "spatialpin/models/backends/opencv_inpainter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

constexpr std::uint64_t kSeed = 20261213;
constexpr int kScenes = 8;

synth::SynthOptions SmallScenes() {
  synth::SynthOptions o;
  o.width = 320;
  o.height = 240;
  o.min_objects = 3;
  o.max_objects = 6;
  return o;
}

TwoStepInput InputOf(const synth::GeneratedScene& g, bool with_depth) {
  TwoStepInput in;
  in.bgr = g.exact.rgb;
  if (with_depth) {
    in.depth_m = g.exact.depth_m;
    in.camera = g.scene.camera;
  }
  for (const synth::ObjectTruth& t : g.truth) in.objects.push_back({t.id, t.description, t.box});
  return in;
}

std::map<int, cv::Mat> ById(const std::vector<cv::Mat>& masks, const std::vector<synth::ObjectTruth>& truth) {
  std::map<int, cv::Mat> out;
  for (const synth::ObjectTruth& t : truth) out[t.id] = masks.at(t.id);
  return out;
}

TEST(MaskIoU, CountsOverlap) {
  cv::Mat a = cv::Mat::zeros(10, 10, CV_8UC1), b = a.clone();
  a(cv::Rect(0, 0, 4, 5)).setTo(255);  // 20 px
  b(cv::Rect(2, 0, 4, 5)).setTo(1);    // 20 px, 10 shared
  EXPECT_DOUBLE_EQ(MaskIoU(a, b), 10.0 / 30.0);
  EXPECT_DOUBLE_EQ(MaskIoU(cv::Mat::zeros(3, 3, CV_8UC1), cv::Mat::zeros(3, 3, CV_8UC1)), 1.0);
  EXPECT_THROW(MaskIoU(a, cv::Mat::zeros(3, 3, CV_8UC1)), Error);
}

// Box + depth with the true visible boxes on exact synth depth; GrabCut
// (RGB only) is reported beside it.
TEST(SegmentationEval, ClassicalSegmentersOnSynthScenes) {
  const BoxDepthSegmenter box_depth;
  const GrabCutSegmenter grabcut;
  IoUStats with_depth, rgb_only;
  for (int i = 0; i < kScenes; ++i) {
    const synth::GeneratedScene g = synth::GenerateScene(kSeed, i, SmallScenes());
    TwoStepInput in = InputOf(g, true);
    for (const ObjectPrompt& o : in.objects) {
      SegmentPrompt p;
      p.object_id = o.id;
      p.box = o.box;
      p.depth_m = in.depth_m;
      p.camera = in.camera;
      with_depth.Add(MaskIoU(box_depth.Segment(in.bgr, p), g.exact.visible.at(o.id)));
      p.depth_m = cv::Mat();
      rgb_only.Add(MaskIoU(grabcut.Segment(in.bgr, p), g.exact.visible.at(o.id)));
    }
  }
  std::cout << fmt::format("box+depth vs visible truth: mean IoU {:.3f} (min {:.3f}, n = {})\n", with_depth.Mean(),
                           with_depth.min, with_depth.count)
            << fmt::format("grabcut (RGB) vs visible truth: mean IoU {:.3f} (min {:.3f}, n = {})\n", rgb_only.Mean(),
                           rgb_only.min, rgb_only.count);
  RecordProperty("box_depth_mean_iou", fmt::format("{:.3f}", with_depth.Mean()));
  RecordProperty("grabcut_mean_iou", fmt::format("{:.3f}", rgb_only.Mean()));
  EXPECT_GE(with_depth.Mean(), 0.9);
  EXPECT_GE(rgb_only.Mean(), 0.5);  // a sanity floor only: GrabCut is the RGB-only fallback
}

// Telea fills the table behind the removed objects: compared with the same
// scene rendered without objects, the filled region must be far closer to it
// than the objects were.
TEST(SegmentationEval, TeleaRestoresSynthBackgrounds) {
  const OpenCvInpainter telea(OpenCvInpainter::Method::kTelea, 5);
  for (int i = 0; i < 4; ++i) {
    const synth::GeneratedScene g = synth::GenerateScene(kSeed, i, SmallScenes());
    synth::SynthScene empty = g.scene;
    empty.objects.clear();
    const cv::Mat truth = synth::RenderScene(empty).rgb;
    cv::Mat hole = cv::Mat::zeros(truth.size(), CV_8UC1);
    for (const synth::ObjectTruth& t : g.truth) hole |= g.exact.amodal.at(t.id);
    cv::dilate(hole, hole, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
    const cv::Mat filled = telea.Inpaint(g.exact.rgb, hole);
    cv::Mat diff;
    cv::absdiff(filled, truth, diff);
    const double err_filled = cv::mean(diff, hole)[0] + cv::mean(diff, hole)[1] + cv::mean(diff, hole)[2];
    cv::absdiff(g.exact.rgb, truth, diff);
    const double err_objects = cv::mean(diff, hole)[0] + cv::mean(diff, hole)[1] + cv::mean(diff, hole)[2];
    std::cout << fmt::format("scene {}: hole MAE (sum of channels) objects {:.1f} -> Telea {:.1f}\n", i,
                             err_objects, err_filled);
    EXPECT_LT(err_filled, 0.5 * err_objects) << "scene " << i;
  }
}

// Eq. 1 on synth: the occlusion-free masks against the amodal truth, versus
// the one-step masks.
TEST(SegmentationEval, TwoStepBeatsOneStepOnOccludedObjects) {
  const BoxDepthSegmenter segmenter;
  const OpenCvInpainter telea;
  TwoStepEval eval;
  for (int i = 0; i < kScenes; ++i) {
    const synth::GeneratedScene g = synth::GenerateScene(kSeed, i, SmallScenes());
    const TwoStepResult r = SegmentOcclusionFree(InputOf(g, true), segmenter, telea);
    AddScene(r, ById(g.exact.visible, g.truth), ById(g.exact.amodal, g.truth), eval);
  }
  std::cout << eval.Summary();
  RecordProperty("one_step_amodal_mean_iou", fmt::format("{:.3f}", eval.one_step_amodal.Mean()));
  RecordProperty("two_step_amodal_mean_iou", fmt::format("{:.3f}", eval.two_step_amodal.Mean()));
  ASSERT_GT(eval.one_step_occluded.count, 0);
  EXPECT_GE(eval.visible.Mean(), 0.9);
  EXPECT_GT(eval.two_step_occluded.Mean(), eval.one_step_occluded.Mean());
  EXPECT_GE(eval.two_step_amodal.Mean(), eval.one_step_amodal.Mean());
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/eval/segmentation_eval/segmentation_eval.h"

#include <algorithm>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size()) throw Error("mask IoU: masks differ in size");
  const cv::Mat ia = a != 0, ib = b != 0;
  const double inter = cv::countNonZero(ia & ib), uni = cv::countNonZero(ia | ib);
  return uni > 0 ? inter / uni : 1.0;
}

void IoUStats::Add(double iou) {
  ++count;
  sum += iou;
  min = std::min(min, iou);
}

std::string TwoStepEval::Summary() const {
  auto line = [](const char* what, const IoUStats& s) {
    return fmt::format("{:<34} mean {:.3f}  min {:.3f}  (n = {})\n", what, s.Mean(), s.count ? s.min : 0.0, s.count);
  };
  return line("one-step vs visible truth", visible) + line("one-step vs amodal truth", one_step_amodal) +
         line("two-step vs amodal truth", two_step_amodal) +
         line("one-step vs amodal, occluded only", one_step_occluded) +
         line("two-step vs amodal, occluded only", two_step_occluded);
}

void AddScene(const TwoStepResult& result, const std::map<int, cv::Mat>& visible_truth,
              const std::map<int, cv::Mat>& amodal_truth, TwoStepEval& eval, double occluded_below) {
  for (const ObjectSegmentation& s : result.objects) {
    const auto vis = visible_truth.find(s.id), amo = amodal_truth.find(s.id);
    if (vis == visible_truth.end() || amo == amodal_truth.end()) {
      throw Error(fmt::format("segmentation eval: no ground-truth mask for object {}", s.id));
    }
    eval.visible.Add(MaskIoU(s.occluded_mask, vis->second));
    const double one = MaskIoU(s.occluded_mask, amo->second), two = MaskIoU(s.occlusion_free_mask, amo->second);
    eval.one_step_amodal.Add(one);
    eval.two_step_amodal.Add(two);
    const double amodal_px = cv::countNonZero(amo->second);
    if (amodal_px > 0 && cv::countNonZero(vis->second) < occluded_below * amodal_px) {
      eval.one_step_occluded.Add(one);
      eval.two_step_occluded.Add(two);
    }
  }
}

}  // namespace spatialpin

#pragma once

#include <map>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/scene/two_step_segmentation.h"

namespace spatialpin {

// Intersection over union of two masks (nonzero = inside); 1 when both are empty.
double MaskIoU(const cv::Mat& a, const cv::Mat& b);

struct IoUStats {
  int count = 0;
  double sum = 0, min = 1.0;
  void Add(double iou);
  double Mean() const { return count > 0 ? sum / count : 0.0; }
};

// How the two-step segmentation of one or more scenes compares with the
// ground truth: the step-1 masks against the visible truth, and both steps
// against the amodal (occlusion-free) truth, over all objects and over the
// occluded ones alone (visible fraction below `occluded_below`).
struct TwoStepEval {
  IoUStats visible;              // step 1 vs visible truth
  IoUStats one_step_amodal;      // step 1 vs amodal truth
  IoUStats two_step_amodal;      // occlusion-free vs amodal truth
  IoUStats one_step_occluded;    // the same two, occluded objects only
  IoUStats two_step_occluded;
  std::string Summary() const;   // one line per figure
};

// Adds one scene's objects; masks are looked up by object id, an object
// without truth is an error naming it.
void AddScene(const TwoStepResult& result, const std::map<int, cv::Mat>& visible_truth,
              const std::map<int, cv::Mat>& amodal_truth, TwoStepEval& eval, double occluded_below = 0.95);

}  // namespace spatialpin

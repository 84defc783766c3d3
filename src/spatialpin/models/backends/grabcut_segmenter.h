#pragma once

#include <cstdint>

#include "spatialpin/models/segmenter.h"

namespace spatialpin {

// RGB-only: cv::grabCut initialised from the prompt's box (outside = certain
// background). Deterministic: OpenCV's RNG is seeded with `seed` per call.
class GrabCutSegmenter : public Segmenter {
 public:
  explicit GrabCutSegmenter(int iterations = 5, std::uint64_t seed = 0);

  std::string Name() const override { return "grabcut"; }
  // Throws spatialpin::Error without a box, or for a box that leaves no
  // background pixels in the image or misses it.
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const override;

 private:
  int iterations_;
  std::uint64_t seed_;
};

}  // namespace spatialpin

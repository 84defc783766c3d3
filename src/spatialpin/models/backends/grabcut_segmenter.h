#pragma once

#include <cstdint>

#include "spatialpin/models/segmenter.h"

namespace spatialpin {

// cv::grabCut in the prompt's box (outside = certain background). Without
// depth it starts from the box alone (RGB only); with depth and a camera it
// starts from the rgbd segmenter's mask (SegmentBoxesJointly: probable
// foreground, its eroded core certain; the rest of the box probable
// background). Deterministic: OpenCV's RNG is seeded with `seed` per call.
class GrabCutSegmenter : public Segmenter {
 public:
  explicit GrabCutSegmenter(int iterations = 5, std::uint64_t seed = 0);

  std::string Name() const override { return "grabcut"; }
  // Throws spatialpin::Error without a box, for a box that leaves no
  // background pixels in the image or misses it, when the depth seed fails
  // (with its reason), and when GrabCut puts the whole box in the background.
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const override;

 private:
  int iterations_;
  std::uint64_t seed_;
};

}  // namespace spatialpin

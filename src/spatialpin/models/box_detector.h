#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/models/model_options.h"
#include "spatialpin/models/segmenter.h"

namespace spatialpin {

struct Detection {
  cv::Rect box;  // image pixels
  double score = 0;
};

// Open-vocabulary detection (OWL-ViT, Grounding DINO style): boxes for a
// text description.
// Thread safety: every method is const and may be called from several
// threads at once on one instance (serve and batch share one per process);
// an implementation that holds mutable state guards it itself.
class BoxDetector {
 public:
  virtual ~BoxDetector() = default;
  virtual std::string Name() const = 0;
  // The detections scoring at least the model card's min_score, best first.
  virtual std::vector<Detection> Detect(const cv::Mat& bgr, const std::string& text) const = 0;
};


// Text prompts for a box-prompted segmenter: the prompt's description goes to
// the detector, its best box to the segmenter (a given box is replaced, so
// each step of the two-step segmentation detects afresh in its own image).
class TextPromptedSegmenter : public Segmenter {
 public:
  TextPromptedSegmenter(std::unique_ptr<BoxDetector> detector, std::unique_ptr<Segmenter> box_segmenter);
  std::string Name() const override;
  // Throws naming the detector and the object when the prompt has no
  // description or nothing scores high enough.
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const override;

 private:
  std::unique_ptr<BoxDetector> detector_;
  std::unique_ptr<Segmenter> box_segmenter_;
};

}  // namespace spatialpin

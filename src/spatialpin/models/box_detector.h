#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/models/depth_estimator.h"  // ModelOptions
#include "spatialpin/models/segmenter.h"

namespace spatialpin {

struct Detection {
  cv::Rect box;  // image pixels
  double score = 0;
};

// Open-vocabulary detection (OWL-ViT, Grounding DINO style): boxes for a
// text description.
class BoxDetector {
 public:
  virtual ~BoxDetector() = default;
  virtual std::string Name() const = 0;
  // The detections scoring at least the model card's min_score, best first.
  virtual std::vector<Detection> Detect(const cv::Mat& bgr, const std::string& text) const = 0;
};

// `spec` is torchscript:MODEL|CARD.json (in-process, OWL-ViT's contract:
// token ids from the card's CLIP tokenizer files; ModelDetector) or
// kserve:URL#MODEL (a detector taking the image and a BYTES text input;
// README "Perception backends" has the tensor contract). A KServe card
// (options.card_path) is optional: without one the input size comes from the
// server's metadata and boxes are xyxy in model-input pixels.
std::unique_ptr<BoxDetector> MakeBoxDetector(const std::string& spec, const ModelOptions& options = {});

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

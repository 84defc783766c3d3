#include <fmt/format.h>

#include "spatialpin/models/box_detector.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

TextPromptedSegmenter::TextPromptedSegmenter(std::unique_ptr<BoxDetector> detector,
                                             std::unique_ptr<Segmenter> box_segmenter)
    : detector_(std::move(detector)), box_segmenter_(std::move(box_segmenter)) {}

std::string TextPromptedSegmenter::Name() const {
  return fmt::format("{} prompted by {}", box_segmenter_->Name(), detector_->Name());
}

cv::Mat TextPromptedSegmenter::Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const {
  if (prompt.description.empty())
    throw Error(fmt::format("{}: object {} has no description (name or description in objects.json) to detect",
                            detector_->Name(), prompt.object_id));
  const std::vector<Detection> found = detector_->Detect(bgr, prompt.description);
  if (found.empty())
    throw Error(fmt::format("{}: nothing matches \"{}\" (object {}) above the card's min_score", detector_->Name(),
                            prompt.description, prompt.object_id));
  SegmentPrompt boxed = prompt;
  boxed.box = found.front().box;
  return box_segmenter_->Segment(bgr, boxed);
}

}  // namespace spatialpin

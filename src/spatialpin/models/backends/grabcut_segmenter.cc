#include "spatialpin/models/backends/grabcut_segmenter.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {

GrabCutSegmenter::GrabCutSegmenter(int iterations, std::uint64_t seed) : iterations_(iterations), seed_(seed) {
  if (iterations < 1) throw Error(fmt::format("grabcut: iterations must be >= 1, got {}", iterations));
}

cv::Mat GrabCutSegmenter::Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("grabcut: image must be 8-bit BGR");
  if (!prompt.box) throw Error(fmt::format("grabcut: object {} has no box prompt", prompt.object_id));
  const cv::Rect box = *prompt.box & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (box.area() == 0) throw Error(fmt::format("grabcut: box of object {} misses the image", prompt.object_id));
  if (box.area() == bgr.cols * bgr.rows) {
    throw Error(fmt::format("grabcut: box of object {} covers the whole image, no background to learn",
                            prompt.object_id));
  }
  cv::Mat labels(bgr.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
  cv::Mat bgd_model, fgd_model;
  cv::theRNG().state = seed_ == 0 ? 0x12345678u : seed_;  // grabCut's k-means draws from it
  cv::grabCut(bgr, labels, box, bgd_model, fgd_model, iterations_, cv::GC_INIT_WITH_RECT);
  // Foreground and probable foreground (labels 1 and 3) have bit 0 set.
  cv::Mat mask = (labels & 1) * 255;
  return mask;
}

}  // namespace spatialpin

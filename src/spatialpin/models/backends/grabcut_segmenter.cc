#include "spatialpin/models/backends/grabcut_segmenter.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/models/backends/rgbd_segmenter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

GrabCutSegmenter::GrabCutSegmenter(int iterations, std::uint64_t seed) : iterations_(iterations), seed_(seed) {
  if (iterations < 1) throw Error(fmt::format("grabcut: iterations must be >= 1, got {}", iterations));
}

cv::Mat GrabCutSegmenter::Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("grabcut: image must be 8-bit BGR");
  const int id = prompt.object_id;
  if (!prompt.box) throw Error(fmt::format("grabcut: object {} has no box prompt", id));
  const cv::Rect box = *prompt.box & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (box.area() == 0)
    throw Error(fmt::format("grabcut: box [{}, {}, {}, {}] of object {} lies outside the {}x{} image", prompt.box->x,
                            prompt.box->y, prompt.box->width, prompt.box->height, id, bgr.cols, bgr.rows));
  if (box.area() == bgr.cols * bgr.rows) {
    throw Error(fmt::format("grabcut: box of object {} covers the whole image, no background to learn", id));
  }
  cv::Mat labels(bgr.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
  int mode = cv::GC_INIT_WITH_RECT;
  const bool depth = !prompt.depth_m.empty() && prompt.camera && prompt.depth_m.size() == bgr.size();
  if (depth) {
    // Seeded from depth: the rgbd mask is probable foreground (its eroded
    // core certain), the rest of the box probable background; the colour
    // models then move the edge to the image's own edges.
    std::vector<BoxPrompt> boxes{{id, *prompt.box}};
    std::vector<cv::Rect> exclude{*prompt.box};
    for (const auto& [other, b] : prompt.other_boxes) boxes.push_back({other, b}), exclude.push_back(b);
    const SupportAnalysis support = AnalyzeSupport(prompt.depth_m, *prompt.camera, prompt.support_plane, exclude);
    const JointMasks joint = SegmentBoxesJointly(bgr, support, boxes);
    if (!joint.errors[0].empty()) {
      throw Error(fmt::format("grabcut: object {}: no depth seed: {}", id, joint.errors[0]));
    }
    labels(box).setTo(cv::GC_PR_BGD);
    labels.setTo(cv::GC_PR_FGD, joint.masks[0]);
    cv::Mat core;
    cv::erode(joint.masks[0], core, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
    labels.setTo(cv::GC_FGD, core);
    mode = cv::GC_INIT_WITH_MASK;
  }
  cv::Mat bgd_model, fgd_model;
  cv::theRNG().state = seed_ == 0 ? 0x12345678u : seed_;  // grabCut's k-means draws from it
  cv::grabCut(bgr, labels, box, bgd_model, fgd_model, iterations_, mode);
  // Foreground and probable foreground (labels 1 and 3) have bit 0 set.
  cv::Mat mask = (labels & 1) * 255;
  if (cv::countNonZero(mask) == 0)
    throw Error(fmt::format("grabcut: object {}: the colour models put every pixel of its box [{}, {}, {}, {}] in the "
                            "background (its colours match the surroundings)",
                            id, box.x, box.y, box.width, box.height));
  return mask;
}

}  // namespace spatialpin

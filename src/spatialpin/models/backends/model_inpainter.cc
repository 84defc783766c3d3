#include "spatialpin/models/backends/model_inpainter.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {

ModelInpainter::ModelInpainter(std::unique_ptr<ModelRunner> runner) : runner_(std::move(runner)) {
  if (runner_->card().kind != OutputKind::kImage)
    throw Error(fmt::format("{}: its card's output kind is {}, not image (an inpainter)", runner_->Name(),
                            runner_->card().KindName()));
}

cv::Mat ModelInpainter::Inpaint(const cv::Mat& bgr, const cv::Mat& mask) const {
  if (bgr.empty() || bgr.type() != CV_8UC3 || mask.size() != bgr.size() || mask.type() != CV_8UC1)
    throw Error(Name() + ": expected an 8-bit BGR image and an 8-bit mask of its size");
  cv::Mat out = bgr.clone();
  if (cv::countNonZero(mask) == 0) return out;  // nothing to fill: no model call
  const ModelCard& card = runner_->card();
  // The model sees the hole's box grown by crop_margin box sizes on every
  // side (or the whole image): context enough, at a fraction of the cost.
  cv::Rect region(0, 0, bgr.cols, bgr.rows);
  if (card.crop_margin > 0) {
    const cv::Rect hole = cv::boundingRect(mask);
    const int grow = int(std::ceil(card.crop_margin * std::max(hole.width, hole.height)));
    region = cv::Rect(hole.x - grow, hole.y - grow, hole.width + 2 * grow, hole.height + 2 * grow) & region;
  }
  const cv::Mat image = bgr(region), hole_mask = mask(region);
  const cv::Mat raw = runner_->Run(image, {{card.mask_input_name, card.MakeMaskBlob(hole_mask)}});
  const std::vector<int> chw = TrailingDims(raw, 3, Name(), "one image (1x3xhxw)");
  if (chw[0] != 3) throw Error(fmt::format("{}: output has {} channels, expected 3 (1x3xhxw)", Name(), chw[0]));
  cv::Mat filled = out(region);
  card.ToBgr(raw, chw[1], chw[2], image.size()).copyTo(filled, hole_mask);
  return out;
}

}  // namespace spatialpin

#include "spatialpin/models/backends/model_segmenter.h"

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// FNV-1a over the pixels and size: the same image is encoded once.
uint64_t ImageHash(const cv::Mat& bgr) {
  uint64_t h = 1469598103934665603ull ^ (uint64_t(bgr.cols) << 32 | uint64_t(bgr.rows));
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* p = bgr.ptr(y);
    for (size_t i = 0; i < bgr.cols * bgr.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

}  // namespace

ModelSegmenter::ModelSegmenter(std::unique_ptr<ModelRunner> runner, std::unique_ptr<ModelRunner> decoder)
    : runner_(std::move(runner)), decoder_(std::move(decoder)) {
  if (runner_->card().kind != OutputKind::kMask)
    throw Error(fmt::format("{}: its card's output kind is {}, not mask (a segmenter)", runner_->Name(),
                            runner_->card().KindName()));
}

std::vector<NamedBlob> ModelSegmenter::Encoding(const cv::Mat& bgr) const {
  const uint64_t hash = ImageHash(bgr);
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (cached_.empty() || hash != cached_hash_) {
    cached_ = runner_->RunAll(bgr);
    cached_hash_ = hash;
  }
  return cached_;
}

cv::Mat ModelSegmenter::Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const {
  if (!prompt.box)
    throw Error(fmt::format("{}: object {} has no box prompt (give its box in objects.json, or a --detector for "
                            "text prompts)",
                            Name(), prompt.object_id));
  const ModelCard& card = runner_->card();
  std::vector<NamedBlob> prompts = {{card.box_input_name, card.BoxToModel(*prompt.box, bgr.size())}};
  if (!card.box_labels_name.empty()) {
    // SAM's labels for a box's two corners: 2 top-left, 3 bottom-right.
    const cv::Mat& box = prompts[0].blob;
    std::vector<int> shape(box.size.p, box.size.p + box.dims - 1);
    if (shape.size() < 2) shape.insert(shape.begin(), 1);
    cv::Mat labels(int(shape.size()), shape.data(), CV_32F);
    for (size_t i = 0; i < labels.total(); ++i) labels.ptr<float>()[i] = i % 2 ? 3.f : 2.f;
    prompts.push_back({card.box_labels_name, labels});
  }
  std::vector<NamedBlob> outs;
  if (decoder_) {
    std::vector<NamedBlob> fed = Encoding(bgr);
    fed.insert(fed.end(), prompts.begin(), prompts.end());
    outs = decoder_->RunAll(cv::Mat(), fed);
  } else {
    outs = runner_->RunAll(bgr, prompts);
  }
  const std::string masks_name = card.masks_name.empty() ? card.output_name : card.masks_name;
  const cv::Mat& raw = BlobNamed(outs, masks_name, Name());
  // ...xKxhxw: K candidate masks (SAM's multimask output), K may be 1.
  if (raw.dims < 2) throw Error(fmt::format("{}: the mask output has {} dimensions", Name(), raw.dims));
  const int h = raw.size[raw.dims - 2], w = raw.size[raw.dims - 1];
  const size_t k = raw.total() / (size_t(h) * w);
  size_t pick = 0;
  if (k > 1) {
    if (card.select_by.empty())
      throw Error(fmt::format("{}: the output holds {} masks and the card has no \"output.select_by\" score to pick one",
                              Name(), k));
    const cv::Mat& scores = BlobNamed(outs, card.select_by, Name());
    if (scores.total() != k)
      throw Error(fmt::format("{}: \"{}\" has {} scores for {} masks", Name(), card.select_by, scores.total(), k));
    for (size_t i = 1; i < k; ++i)
      if (scores.ptr<float>()[i] > scores.ptr<float>()[pick]) pick = i;
  }
  const cv::Mat map(h, w, CV_32F, const_cast<float*>(raw.ptr<float>()) + pick * size_t(h) * w);
  return card.ToMask(map, bgr.size());
}

}  // namespace spatialpin

#include "spatialpin/models/backends/model_detector.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

ModelDetector::ModelDetector(std::unique_ptr<ModelRunner> runner) : runner_(std::move(runner)) {
  const ModelCard& card = runner_->card();
  if (card.kind != OutputKind::kBoxes)
    throw Error(fmt::format("{}: its card's output kind is {}, not boxes (a detector)", Name(), card.KindName()));
  if (card.vocab_path.empty())
    throw Error(fmt::format("{}: its card names no \"tokenizer\" (vocab and merges files) for the text input", Name()));
  try {
    tokenizer_ = ClipTokenizer::Load(card.vocab_path, card.merges_path);
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: its tokenizer does not load: {}", Name(), e.what()));
  }
}

std::vector<Detection> ModelDetector::Detect(const cv::Mat& bgr, const std::string& text) const {
  const ModelCard& card = runner_->card();
  const ClipTokenizer::Encoding enc = tokenizer_->Encode(text, card.context_length, card.pad_id);
  const auto row = [](const std::vector<int64_t>& v) {
    cv::Mat m(1, int(v.size()), CV_32S);
    for (size_t i = 0; i < v.size(); ++i) m.at<int>(0, int(i)) = int(v[i]);
    return m;
  };
  const std::vector<NamedBlob> outs = runner_->RunAll(
      bgr, {{card.text_ids_name, row(enc.ids), BlobType::kInt64}, {card.text_mask_name, row(enc.attention_mask), BlobType::kInt64}});
  const cv::Mat& scores = BlobNamed(outs, card.scores_name, Name());
  const cv::Mat& boxes = BlobNamed(outs, card.boxes_name, Name());
  if (boxes.total() != 4 * scores.total())
    throw Error(fmt::format("{}: {} box values for {} scores (expected [1, P, 4] boxes for [1, P, 1] scores)", Name(),
                            boxes.total(), scores.total()));
  std::vector<Detection> found;
  for (size_t i = 0; i < scores.total(); ++i) {
    const double raw = scores.ptr<float>()[i];
    const double score = card.score_logits ? 1 / (1 + std::exp(-raw)) : raw;
    const cv::Rect box = card.BoxFromModel(boxes.ptr<float>() + 4 * i, bgr.size());
    if (score >= card.min_score && !box.empty()) found.push_back({box, score});
  }
  std::stable_sort(found.begin(), found.end(), [](const Detection& a, const Detection& b) { return a.score > b.score; });
  return found;
}

}  // namespace spatialpin

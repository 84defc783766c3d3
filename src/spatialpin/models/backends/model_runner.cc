#include "spatialpin/models/backends/model_runner.h"

#include <filesystem>

#include <fmt/format.h>

#include "spatialpin/models/backend_spec.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

OnnxRunner::OnnxRunner(const std::string& path, ModelCard card) : ModelRunner(std::move(card)), path_(path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such file", Name()));
  try {
    net_ = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("{}: cannot load (corrupt file or an op OpenCV DNN lacks): {}", Name(), e.what()));
  }
  if (net_.empty()) throw Error(fmt::format("{}: OpenCV DNN read an empty network", Name()));
}

cv::Mat OnnxRunner::Run(const cv::Mat& bgr) const {
  const cv::Mat blob = card_.MakeInputBlob(bgr);
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    net_.setInput(blob, card_.input_name);
    return net_.forward(card_.output_name).clone();
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("{}: inference failed on a {}x{} input (does the card's input size fit the model?): {}",
                            Name(), card_.input_width, card_.input_height, e.what()));
  }
}

KServeRunner::KServeRunner(KServeClient client, ModelCard card, std::string input_name)
    : ModelRunner(std::move(card)), client_(std::move(client)), input_name_(std::move(input_name)) {}

cv::Mat KServeRunner::Run(const cv::Mat& bgr) const {
  const cv::Mat blob = card_.MakeInputBlob(bgr);
  KServeTensor in{input_name_, {1, 3, card_.input_height, card_.input_width}, {}};
  in.data.assign(blob.ptr<float>(), blob.ptr<float>() + blob.total());
  const auto outs = client_.Infer({in});
  const KServeTensor* out = outs.empty() ? nullptr : &outs.front();
  for (const auto& t : outs)
    if (!card_.output_name.empty() && t.name == card_.output_name) out = &t;
  if (!out) throw Error(Name() + ": the reply holds no output tensor");
  std::vector<int> dims(out->shape.begin(), out->shape.end());
  if (dims.empty()) dims = {1};
  return cv::Mat(int(dims.size()), dims.data(), CV_32F, const_cast<float*>(out->data.data())).clone();
}

std::unique_ptr<ModelRunner> MakeModelRunner(const std::string& spec, const std::string& what,
                                             const std::string& card_path, const nlohmann::json& default_output,
                                             const KServeOptions& options) {
  const BackendSpec b = ParseBackendSpec(spec, what);
  if (b.kind == "onnx") {
    const ModelCard card = ModelCard::Load(card_path.empty() ? CardPathFor(b.path) : std::filesystem::path(card_path));
    return std::make_unique<OnnxRunner>(b.path, card);
  }
  if (b.kind != "kserve") throw Error(fmt::format("{} \"{}\": not a model backend", what, spec));
  KServeClient client(b.url, b.model, options);
  const KServeModelInfo info = client.Metadata();
  ModelCard card;
  if (!card_path.empty()) {
    card = ModelCard::Load(card_path);
  } else {
    const auto& s = info.input_shape;
    if (s.size() != 4 || s[0] > 1 || s[1] != 3 || s[2] < 1 || s[3] < 1)
      throw Error(fmt::format("{}: metadata input shape is not 1x3xHxW with fixed H and W; give a model card",
                              client.Describe()));
    card = ModelCard::FromJson({{"input_height", s[2]}, {"input_width", s[3]}, {"output", default_output}},
                               client.Describe() + " default card");
  }
  if (card.output_name.empty()) card.output_name = info.output_name;
  const std::string input = card.input_name.empty() ? info.input_name : card.input_name;
  return std::make_unique<KServeRunner>(std::move(client), std::move(card), input);
}

}  // namespace spatialpin

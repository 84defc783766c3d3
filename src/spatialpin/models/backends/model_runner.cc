#include "spatialpin/models/backends/model_runner.h"

#include <filesystem>

#include <fmt/format.h>

#include "spatialpin/models/backend_spec.h"
#include "spatialpin/models/backends/torch_runner.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

constexpr const char* kTorchHint =
    "the torchscript: backend runs such models (export with torch.jit.trace; README \"Models in-process\")";

// OpenCV's message without its "OpenCV(4.6.0) /path/file.cpp:123: error: (-2:...)" preamble.
std::string OpenCvWhy(const cv::Exception& e) { return e.err.empty() ? e.what() : e.err; }

}  // namespace

const cv::Mat& BlobNamed(const std::vector<NamedBlob>& blobs, const std::string& name, const std::string& what) {
  for (const NamedBlob& b : blobs)
    if (name.empty() || b.name == name) return b.blob;
  std::string have;
  for (const NamedBlob& b : blobs) have += (have.empty() ? "" : ", ") + b.name;
  throw Error(fmt::format("{}: no output \"{}\" (the model returns: {})", what, name, have.empty() ? "nothing" : have));
}

std::vector<NamedBlob> ModelRunner::RunAll(const cv::Mat& bgr, const std::vector<NamedBlob>& extra) const {
  return {{card_.output_name.empty() ? "output0" : card_.output_name, Run(bgr, extra)}};
}

OnnxRunner::OnnxRunner(const std::string& path, ModelCard card) : ModelRunner(std::move(card)), path_(path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such file", Name()));
  try {
    net_ = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    // OpenCV names the node and its op type ("onnx_node!/Expand ... of type Expand").
    throw Error(fmt::format("{}: OpenCV DNN cannot load it (a corrupt file, or an op or node it lacks: {}); {}", Name(),
                            OpenCvWhy(e), kTorchHint));
  }
  if (net_.empty()) throw Error(fmt::format("{}: OpenCV DNN read an empty network", Name()));
  // Layer fusion silently drops a scalar Mul/Div/Add, ReLU or Sigmoid after a
  // MatMul of two variable inputs (measured with OpenCV 4.6): never fuse.
  net_.enableFusion(false);
}

std::string OnnxRunner::FailingLayer(const std::vector<NamedBlob>& fed) const {
  // OpenCV allocates the whole net before any forward, so a failure is
  // found by shape inference, layer by layer in topological order: each
  // layer's shapes are computed from its own inputs only, so the first layer
  // whose inference throws is where the graph breaks.
  const auto input_layer = net_.getLayer(0);
  std::vector<cv::dnn::MatShape> input_shapes(fed.size());
  for (const NamedBlob& b : fed) {
    const int index = fed.size() == 1 ? 0 : input_layer->outputNameToIndex(b.name);
    if (index < 0 || index >= int(fed.size())) return "";
    input_shapes[index] = cv::dnn::MatShape(b.blob.size.p, b.blob.size.p + b.blob.dims);
  }
  for (const std::string& name : net_.getLayerNames()) {
    std::vector<cv::dnn::MatShape> in, out;
    try {
      net_.getLayerShapes(input_shapes, net_.getLayerId(name), in, out);
    } catch (const cv::Exception&) {
      return fmt::format("node \"{}\" (op {})", name, net_.getLayer(name)->type);
    }
  }
  return "";
}

cv::Mat OnnxRunner::Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra) const {
  const cv::Mat blob = card_.MakeInputBlob(bgr);
  for (const NamedBlob& b : extra)
    if (b.type != BlobType::kFloat32)
      throw Error(fmt::format("{}: input \"{}\" is {}; OpenCV DNN feeds float inputs only; {}", Name(), b.name,
                              b.type == BlobType::kInt64 ? "int64" : "bool", kTorchHint));
  std::lock_guard<std::mutex> lock(mutex_);
  // With several inputs OpenCV needs every name; the image's defaults to "image".
  const std::string input_name = extra.empty() || !card_.input_name.empty() ? card_.input_name : "image";
  try {
    net_.setInput(blob, input_name);
    for (const NamedBlob& b : extra) net_.setInput(b.blob, b.name);
    return net_.forward(card_.output_name).clone();
  } catch (const cv::Exception& e) {
    std::vector<NamedBlob> fed = {{input_name, blob}};
    fed.insert(fed.end(), extra.begin(), extra.end());
    const std::string layer = FailingLayer(fed);
    throw Error(fmt::format("{}: OpenCV DNN failed at {} on a {}x{}x{}x{} input (the card's input size): {}; {}", Name(),
                            layer.empty() ? "an unknown layer" : layer, blob.size[0], blob.size[1], blob.size[2],
                            blob.size[3], OpenCvWhy(e), kTorchHint));
  }
}

KServeRunner::KServeRunner(KServeClient client, ModelCard card, std::string input_name)
    : ModelRunner(std::move(card)), client_(std::move(client)), input_name_(std::move(input_name)) {}

cv::Mat KServeRunner::Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra) const {
  const auto tensor = [](const std::string& name, const cv::Mat& blob) {
    KServeTensor t{name, std::vector<int64_t>(blob.size.p, blob.size.p + blob.dims), {}};
    t.data.assign(blob.ptr<float>(), blob.ptr<float>() + blob.total());
    return t;
  };
  std::vector<KServeTensor> inputs = {tensor(input_name_, card_.MakeInputBlob(bgr))};
  for (const NamedBlob& b : extra) inputs.push_back(tensor(b.name, b.blob));
  const auto outs = client_.Infer(inputs);
  const KServeTensor* out = outs.empty() ? nullptr : &outs.front();
  for (const auto& t : outs)
    if (!card_.output_name.empty() && t.name == card_.output_name) out = &t;
  if (!out) throw Error(Name() + ": the reply holds no output tensor");
  std::vector<int> dims(out->shape.begin(), out->shape.end());
  if (dims.empty()) dims = {1};
  return cv::Mat(int(dims.size()), dims.data(), CV_32F, const_cast<float*>(out->data.data())).clone();
}

std::vector<int> TrailingDims(const cv::Mat& raw, int keep, const std::string& what, const std::string& expected) {
  int first = 0;
  while (raw.dims - first > keep && raw.size[first] == 1) ++first;
  if (raw.dims - first != keep) {
    std::string shape;
    for (int i = 0; i < raw.dims; ++i) shape += (i ? "x" : "") + std::to_string(raw.size[i]);
    throw Error(fmt::format("{}: output shape {} is not {}", what, shape, expected));
  }
  return std::vector<int>(raw.size.p + first, raw.size.p + raw.dims);
}

ModelCard KServeCard(const KServeClient& client, const KServeModelInfo& info, const std::string& card_path,
                     const nlohmann::json& default_output) {
  if (!card_path.empty()) return ModelCard::Load(card_path);
  const auto& s = info.input_shape;
  if (s.size() != 4 || s[0] > 1 || s[1] != 3 || s[2] < 1 || s[3] < 1)
    throw Error(fmt::format("{}: metadata input shape is not 1x3xHxW with fixed H and W; give a model card",
                            client.Describe()));
  return ModelCard::FromJson({{"input_height", s[2]}, {"input_width", s[3]}, {"output", default_output}},
                             client.Describe() + " default card");
}

std::unique_ptr<ModelRunner> MakeModelRunner(const std::string& spec, const std::string& what,
                                             const std::string& card_path, const nlohmann::json& default_output,
                                             const KServeOptions& options, int threads) {
  const BackendSpec b = ParseBackendSpec(spec, what);
  if (b.kind == "onnx" || b.kind == "torchscript") {
    std::string model = b.path;
    ModelCard card;
    if (std::filesystem::path(b.path).extension() == ".json") {
      card = ModelCard::Load(b.path);
      if (card.model_path.empty())
        throw Error(fmt::format("{} \"{}\": the card names no \"model\" file", what, spec));
      model = card.model_path;
    } else {
      card = ModelCard::Load(card_path.empty() ? CardPathFor(b.path) : std::filesystem::path(card_path));
    }
    if (b.kind == "torchscript") return std::make_unique<TorchRunner>(model, card, threads);
    return std::make_unique<OnnxRunner>(model, card);
  }
  if (b.kind != "kserve") throw Error(fmt::format("{} \"{}\": not a model backend", what, spec));
  KServeClient client(b.url, b.model, options);
  const KServeModelInfo info = client.Metadata();
  ModelCard card = KServeCard(client, info, card_path, default_output);
  if (card.output_name.empty()) card.output_name = info.output_name;
  const std::string input = card.input_name.empty() ? info.input_name : card.input_name;
  return std::make_unique<KServeRunner>(std::move(client), std::move(card), input);
}

std::unique_ptr<ModelRunner> MakeDecoderRunner(const ModelCard& card, int threads) {
  if (card.decoder_path.empty()) return nullptr;
  ModelCard decoder = card;
  decoder.model_path = card.decoder_path;
  decoder.inputs = card.decoder_inputs;
  decoder.outputs = card.decoder_outputs;
  decoder.input_name = decoder.output_name = "";
  if (std::filesystem::path(card.decoder_path).extension() == ".onnx")
    return std::make_unique<OnnxRunner>(card.decoder_path, decoder);
  return std::make_unique<TorchRunner>(card.decoder_path, decoder, threads);
}

}  // namespace spatialpin

#include "spatialpin/models/registry.h"
#include "spatialpin/models/backends/kserve_detector.h"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/models/backend_spec.h"
#include "spatialpin/models/backends/model_detector.h"
#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// The KServe client carries FP32 tensors only; the detector's BYTES text
// input needs its own request, so its reply is read here too.
const nlohmann::json& OutputNamed(const nlohmann::json& reply, const std::string& name, const std::string& what) {
  if (reply.is_object() && reply.contains("outputs") && reply["outputs"].is_array())
    for (const auto& o : reply["outputs"])
      if (o.is_object() && o.value("name", "") == name && o.contains("data")) return o;
  throw Error(fmt::format("{}: the reply has no output \"{}\" with \"data\"", what, name));
}

// Row-major values of a flat or nested "data" array.
void AppendNumbers(const nlohmann::json& data, std::vector<float>& out, const std::string& name,
                   const std::string& what) {
  if (data.is_array()) {
    for (const auto& e : data) AppendNumbers(e, out, name, what);
  } else if (data.is_number()) {
    out.push_back(data.get<float>());
  } else {
    throw Error(fmt::format("{}: output \"{}\" holds a non-number", what, name));
  }
}

std::vector<float> Numbers(const nlohmann::json& reply, const std::string& name, const std::string& what) {
  std::vector<float> out;
  AppendNumbers(OutputNamed(reply, name, what)["data"], out, name, what);
  return out;
}

}  // namespace

KServeDetector::KServeDetector(const std::string& url, const std::string& model, const ModelOptions& options)
    : client_(url, model, options.kserve), infer_url_(url + "/v2/models/" + model + "/infer"),
      options_(options.kserve) {
  const KServeModelInfo info = client_.Metadata();
  card_ = KServeCard(client_, info, options.card_path, {{"kind", "boxes"}});
  if (card_.kind != OutputKind::kBoxes)
    throw Error(fmt::format("{}: its card's output kind is {}, not boxes (a detector)", Name(), card_.KindName()));
  input_name_ = card_.input_name.empty() ? info.input_name : card_.input_name;
}

std::vector<Detection> KServeDetector::Detect(const cv::Mat& bgr, const std::string& text) const {
  const std::string what = fmt::format("{}: POST /v2/models/.../infer for \"{}\"", Name(), text);
  const cv::Mat blob = card_.MakeInputBlob(bgr);
  nlohmann::json request;
  request["inputs"] = {
      {{"name", input_name_},
       {"shape", {1, 3, card_.input_height, card_.input_width}},
       {"datatype", "FP32"},
       {"data", std::vector<float>(blob.ptr<float>(), blob.ptr<float>() + blob.total())}},
      {{"name", card_.text_input_name}, {"shape", {1}}, {"datatype", "BYTES"}, {"data", {text}}}};
  HttpRequest http;
  http.method = "POST";
  http.url = infer_url_;
  http.headers = {"Content-Type: application/json"};
  http.body = request.dump();
  const std::string body = SendWithRetries(http, options_, what).body;
  nlohmann::json reply;
  try {
    reply = nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception&) {
    throw Error(fmt::format("{}: malformed JSON in the reply: \"{}\"", what, BodyExcerpt(body)));
  }
  const std::vector<float> boxes = Numbers(reply, card_.boxes_name, what);
  const std::vector<float> scores = Numbers(reply, card_.scores_name, what);
  if (boxes.size() != 4 * scores.size())
    throw Error(fmt::format("{}: {} box values for {} scores (expected 4 per score)", what, boxes.size(),
                            scores.size()));
  std::vector<Detection> found;
  for (size_t i = 0; i < scores.size(); ++i) {
    const cv::Rect box = card_.BoxFromModel(&boxes[4 * i], bgr.size());
    if (scores[i] >= card_.min_score && !box.empty()) found.push_back({box, scores[i]});
  }
  std::stable_sort(found.begin(), found.end(), [](const Detection& a, const Detection& b) { return a.score > b.score; });
  return found;
}

std::unique_ptr<BoxDetector> MakeBoxDetector(const std::string& spec, const ModelOptions& options) {
  const BackendSpec b = ParseBackendSpec(spec, "--detector", {});
  if (b.kind == "torchscript")
    return std::make_unique<ModelDetector>(
        MakeModelRunner(spec, "--detector", options.card_path, {}, options.kserve, options.threads));
  if (b.kind == "onnx")
    throw Error(fmt::format("--detector \"{}\": OpenCV DNN cannot feed a detector's int64 token ids nor load "
                            "OWL-ViT's graph; export it to TorchScript and use torchscript:MODEL",
                            spec));
  if (b.kind != "kserve")
    throw Error(fmt::format("--detector \"{}\": expected torchscript:MODEL or kserve:URL#MODEL (a text-prompted box "
                            "detector)",
                            spec));
  return std::make_unique<KServeDetector>(b.url, b.model, options);
}

}  // namespace spatialpin

#include "spatialpin/models/backends/kserve_client.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

void FlattenNumbers(const nlohmann::json& j, std::vector<float>& out, const std::string& what) {
  if (j.is_array()) {
    for (const auto& e : j) FlattenNumbers(e, out, what);
  } else if (j.is_number()) {
    out.push_back(j.get<float>());
  } else {
    throw Error(what + ": output \"data\" holds a non-number");
  }
}

std::vector<int64_t> Shape(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array()) throw Error(what + ": \"shape\" must be an array of integers");
  std::vector<int64_t> s;
  for (const auto& d : j) {
    if (!d.is_number_integer()) throw Error(what + ": \"shape\" must be an array of integers");
    s.push_back(d.get<int64_t>());
  }
  return s;
}

nlohmann::json ParseJson(const std::string& body, const std::string& what) {
  try {
    return nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception&) {
    throw Error(fmt::format("{}: malformed JSON in the reply: \"{}\"", what, BodyExcerpt(body)));
  }
}

}  // namespace

KServeClient::KServeClient(std::string base_url, std::string model, KServeOptions options)
    : base_url_(std::move(base_url)), model_(std::move(model)), options_(options) {
  while (!base_url_.empty() && base_url_.back() == '/') base_url_.pop_back();
  if (options_.max_attempts < 1) throw Error(Describe() + ": max_attempts must be at least 1");
}

std::string KServeClient::Describe() const {
  return fmt::format("kserve model {} at {}", model_, RedactUrl(base_url_));
}

HttpResponse KServeClient::Request(const std::string& method, const std::string& path, const std::string& body) const {
  HttpRequest request;
  request.method = method;
  request.url = base_url_ + path;
  request.headers = {"Content-Type: application/json"};
  request.body = body;
  return SendWithRetries(request, options_, fmt::format("{}: {} {}", Describe(), method, path));
}

void KServeClient::CheckReady() const {
  Request("GET", "/v2/health/ready", "");
  Request("GET", "/v2/models/" + model_ + "/ready", "");
}

KServeModelInfo KServeClient::Metadata() const {
  const std::string path = "/v2/models/" + model_;
  const std::string what = fmt::format("{}: GET {}", Describe(), path);
  const nlohmann::json j = ParseJson(Request("GET", path, "").body, what);
  KServeModelInfo info;
  const auto first = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key) || !j[key].is_array() || j[key].empty() || !j[key][0].is_object() ||
        !j[key][0].contains("name") || !j[key][0]["name"].is_string())
      throw Error(fmt::format("{}: metadata lacks \"{}\" with a named tensor", what, key));
    return j[key][0];
  };
  const auto& in = first("inputs");
  info.input_name = in["name"].get<std::string>();
  if (in.contains("shape")) info.input_shape = Shape(in["shape"], what);
  info.output_name = first("outputs")["name"].get<std::string>();
  return info;
}

std::vector<KServeTensor> KServeClient::Infer(const std::vector<KServeTensor>& inputs) const {
  const std::string path = "/v2/models/" + model_ + "/infer";
  const std::string what = fmt::format("{}: POST {}", Describe(), path);
  nlohmann::json req;
  req["inputs"] = nlohmann::json::array();
  for (const auto& t : inputs)
    req["inputs"].push_back({{"name", t.name}, {"shape", t.shape}, {"datatype", "FP32"}, {"data", t.data}});
  const nlohmann::json j = ParseJson(Request("POST", path, req.dump()).body, what);
  if (!j.is_object() || !j.contains("outputs") || !j["outputs"].is_array())
    throw Error(what + ": the reply has no \"outputs\" array");
  std::vector<KServeTensor> outs;
  for (const auto& o : j["outputs"]) {
    if (!o.is_object() || !o.contains("shape") || !o.contains("data"))
      throw Error(what + ": an output lacks \"shape\" or \"data\"");
    KServeTensor t;
    t.name = o.value("name", "");
    t.shape = Shape(o["shape"], what);
    FlattenNumbers(o["data"], t.data, what);
    int64_t count = 1;
    for (int64_t d : t.shape) count *= d;
    if (count != int64_t(t.data.size()))
      throw Error(fmt::format("{}: output \"{}\" has {} values for shape of {}", what, t.name, t.data.size(), count));
    outs.push_back(std::move(t));
  }
  return outs;
}

}  // namespace spatialpin

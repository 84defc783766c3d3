#include "spatialpin/models/kserve_client.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include <curl/curl.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

size_t AppendBody(char* data, size_t size, size_t n, void* out) {
  static_cast<std::string*>(out)->append(data, size * n);
  return size * n;
}

// Captures Retry-After (delta-seconds form; HTTP dates are ignored).
size_t ReadHeader(char* data, size_t size, size_t n, void* out) {
  std::string line(data, size * n);
  std::string lower = line;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.rfind("retry-after:", 0) == 0) {
    char* end = nullptr;
    const double s = std::strtod(line.c_str() + 12, &end);
    if (end != line.c_str() + 12 && s >= 0) *static_cast<double*>(out) = s;
  }
  return size * n;
}

bool Retryable(long status) { return status == 429 || status >= 500; }

std::string Snippet(const std::string& body) {
  std::string s = body.substr(0, 200);
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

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
    throw Error(fmt::format("{}: malformed JSON in the reply: \"{}\"", what, Snippet(body)));
  }
}

}  // namespace

std::string RedactUrl(const std::string& url) {
  std::string u = url.substr(0, url.find('?'));
  const auto scheme = u.find("://");
  const auto host_start = scheme == std::string::npos ? 0 : scheme + 3;
  const auto at = u.find('@', host_start);
  const auto slash = u.find('/', host_start);
  if (at != std::string::npos && (slash == std::string::npos || at < slash)) u.erase(host_start, at + 1 - host_start);
  return u;
}

KServeClient::KServeClient(std::string base_url, std::string model, KServeOptions options)
    : base_url_(std::move(base_url)), model_(std::move(model)), options_(options) {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  while (!base_url_.empty() && base_url_.back() == '/') base_url_.pop_back();
  if (options_.max_attempts < 1) throw Error(Describe() + ": max_attempts must be at least 1");
}

std::string KServeClient::Describe() const {
  return fmt::format("kserve model {} at {}", model_, RedactUrl(base_url_));
}

KServeClient::Response KServeClient::Request(const std::string& method, const std::string& path,
                                             const std::string& body) const {
  const std::string what = fmt::format("{}: {} {}", Describe(), method, path);
  std::mt19937 rng(options_.seed);
  std::uniform_real_distribution<double> jitter(0.5, 1.0);
  std::string last_problem;
  for (int attempt = 1; attempt <= options_.max_attempts; ++attempt) {
    std::unique_ptr<CURL, decltype(&curl_easy_cleanup)> curl(curl_easy_init(), &curl_easy_cleanup);
    if (!curl) throw Error(what + ": could not start libcurl");
    Response r;
    double retry_after = -1;
    const std::string url = base_url_ + path;
    curl_slist* headers = curl_slist_append(nullptr, "Content-Type: application/json");
    std::unique_ptr<curl_slist, decltype(&curl_slist_free_all)> header_guard(headers, &curl_slist_free_all);
    curl_easy_setopt(curl.get(), CURLOPT_URL, url.c_str());
    curl_easy_setopt(curl.get(), CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(curl.get(), CURLOPT_TIMEOUT_MS, long(options_.timeout_s * 1000));
    curl_easy_setopt(curl.get(), CURLOPT_CONNECTTIMEOUT_MS, long(options_.connect_timeout_s * 1000));
    curl_easy_setopt(curl.get(), CURLOPT_WRITEFUNCTION, AppendBody);
    curl_easy_setopt(curl.get(), CURLOPT_WRITEDATA, &r.body);
    curl_easy_setopt(curl.get(), CURLOPT_HEADERFUNCTION, ReadHeader);
    curl_easy_setopt(curl.get(), CURLOPT_HEADERDATA, &retry_after);
    curl_easy_setopt(curl.get(), CURLOPT_HTTPHEADER, headers);
    if (method == "POST") {
      curl_easy_setopt(curl.get(), CURLOPT_POSTFIELDS, body.c_str());
      curl_easy_setopt(curl.get(), CURLOPT_POSTFIELDSIZE, long(body.size()));
    }
    const CURLcode rc = curl_easy_perform(curl.get());
    bool retry = false;
    if (rc != CURLE_OK) {
      last_problem = rc == CURLE_OPERATION_TIMEDOUT
                         ? fmt::format("timed out after {} s", options_.timeout_s)
                         : fmt::format("connection failed ({})", curl_easy_strerror(rc));
      retry = rc == CURLE_OPERATION_TIMEDOUT || rc == CURLE_COULDNT_CONNECT || rc == CURLE_COULDNT_RESOLVE_HOST ||
              rc == CURLE_GOT_NOTHING || rc == CURLE_SEND_ERROR || rc == CURLE_RECV_ERROR;
      if (!retry) throw Error(fmt::format("{}: {}", what, last_problem));
    } else {
      curl_easy_getinfo(curl.get(), CURLINFO_RESPONSE_CODE, &r.status);
      if (r.status >= 200 && r.status < 300) return r;
      last_problem = fmt::format("HTTP {}: \"{}\"", r.status, Snippet(r.body));
      if (!Retryable(r.status)) throw Error(fmt::format("{}: {}", what, last_problem));
      retry = true;
    }
    if (attempt == options_.max_attempts) break;
    double delay = options_.backoff_s * std::pow(2.0, attempt - 1) * jitter(rng);
    if (retry_after >= 0) delay = std::max(delay, retry_after);
    delay = std::min(delay, options_.max_backoff_s);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  }
  throw Error(fmt::format("{}: {} (gave up after {} attempts)", what, last_problem, options_.max_attempts));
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

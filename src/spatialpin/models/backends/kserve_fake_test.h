#pragma once

// Test support: a KServe v2 REST server on loopback (health, model ready,
// metadata, infer with JSON tensors) serving the models a test registers,
// with an injectable fault on the infer endpoint. Include after Eigen and
// OpenCV: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen.

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace spatialpin::testing {

enum class Fault { kNone, k503Once, k429Once, k500Always, kSlow, kMalformed };

struct FakeModel {
  nlohmann::json metadata;  // the reply to GET /v2/models/{name}
  // The reply's "outputs" for a parsed infer request; a handler refusing
  // the request sets res.status (>= 400) and the return value is ignored.
  std::function<nlohmann::json(const nlohmann::json& request, httplib::Response& res)> infer;
};

class FakeKServe {
 public:
  explicit FakeKServe(std::map<std::string, FakeModel> models, Fault fault = Fault::kNone)
      : models_(std::move(models)), fault_(fault) {
    const auto json = [](httplib::Response& res, const std::string& body) { res.set_content(body, "application/json"); };
    svr_.Get("/v2/health/ready", [json](const httplib::Request&, httplib::Response& res) { json(res, "{}"); });
    svr_.Get(R"(/v2/models/([^/]+)/ready)", [this, json](const httplib::Request& req, httplib::Response& res) {
      if (models_.count(req.matches[1])) json(res, "{}"); else res.status = 404;
    });
    svr_.Get(R"(/v2/models/([^/]+))", [this, json](const httplib::Request& req, httplib::Response& res) {
      const auto m = models_.find(req.matches[1]);
      if (m == models_.end()) {
        res.status = 404;
        json(res, R"({"error": "no such model"})");
      } else {
        json(res, m->second.metadata.dump());
      }
    });
    svr_.Post(R"(/v2/models/([^/]+)/infer)", [this](const httplib::Request& req, httplib::Response& res) {
      Infer(req, res);
    });
    port_ = svr_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { svr_.listen_after_bind(); });
    // httplib's stop() is a no-op before the accept loop runs, so wait for it.
    while (!svr_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~FakeKServe() {
    svr_.stop();
    thread_.join();
  }
  FakeKServe(const FakeKServe&) = delete;
  FakeKServe& operator=(const FakeKServe&) = delete;

  std::string Url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int infer_calls() const { return calls_; }
  double seconds_between_first_two_calls() const {
    return std::chrono::duration<double>(second_call_ - first_call_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;

  void Infer(const httplib::Request& req, httplib::Response& res) {
    const int call = ++calls_;
    (call == 1 ? first_call_ : second_call_) = Clock::now();
    if ((fault_ == Fault::k503Once && call == 1) || fault_ == Fault::k500Always) {
      res.status = call == 1 && fault_ == Fault::k503Once ? 503 : 500;
      res.set_content(R"({"error": "model is loading"})", "application/json");
      return;
    }
    if (fault_ == Fault::k429Once && call == 1) {
      res.status = 429;
      res.set_header("Retry-After", "1");
      return;
    }
    if (fault_ == Fault::kSlow) std::this_thread::sleep_for(std::chrono::milliseconds(800));
    if (fault_ == Fault::kMalformed) {
      res.set_content(R"({"outputs": [{"name": "depth", )", "application/json");
      return;
    }
    const auto m = models_.find(req.matches[1]);
    if (m == models_.end()) {
      res.status = 404;
      return;
    }
    const nlohmann::json outputs = m->second.infer(nlohmann::json::parse(req.body), res);
    if (res.status >= 400) return;
    res.set_content(nlohmann::json({{"model_name", m->first}, {"outputs", outputs}}).dump(), "application/json");
  }

  std::map<std::string, FakeModel> models_;
  httplib::Server svr_;
  Fault fault_;
  int port_ = 0;
  std::thread thread_;
  std::atomic<int> calls_{0};
  Clock::time_point first_call_, second_call_;
};

// The metadata of a model with named 1x3xHxW image input (first) and an output.
inline nlohmann::json ImageModelMetadata(const std::string& name, int h, int w, const std::string& output) {
  return {{"name", name},
          {"inputs", {{{"name", "pixels"}, {"datatype", "FP32"}, {"shape", {1, 3, h, w}}}}},
          {"outputs", {{{"name", output}, {"datatype", "FP32"}}}}};
}

// The request's input named `name`; null when absent.
inline nlohmann::json InputNamed(const nlohmann::json& request, const std::string& name) {
  for (const auto& in : request.value("inputs", nlohmann::json::array()))
    if (in.value("name", "") == name) return in;
  return nullptr;
}

}  // namespace spatialpin::testing

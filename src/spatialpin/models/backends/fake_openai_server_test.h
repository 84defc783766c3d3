#pragma once

// Test support: a real HTTP server on loopback that plays an OpenAI-compatible
// Chat Completions endpoint, records what clients send and replies from a
// script, then with an echo of the last message's text and its image count.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>  // before httplib: its <resolv.h> `_res` macro breaks Eigen/OpenCV headers

#include <httplib.h>

namespace spatialpin::testing {

// One scripted answer. An empty body with status 200 means the default echo.
struct ScriptedReply {
  int status = 200;
  std::string body;
  std::string retry_after;  // Retry-After header when not empty
  int delay_ms = 0;         // wait before answering (cut short when the server stops)
};

// A Chat Completions body with `text` as choices[0].message.content.
inline std::string CompletionBody(const std::string& text, const std::string& model = "served-model") {
  return nlohmann::json({{"id", "chatcmpl-1"},
                         {"object", "chat.completion"},
                         {"model", model},
                         {"choices",
                          {{{"index", 0},
                            {"message", {{"role", "assistant"}, {"content", text}}},
                            {"finish_reason", "stop"}}}},
                         {"usage", {{"prompt_tokens", 11}, {"completion_tokens", 7}, {"total_tokens", 18}}}})
      .dump();
}

// Replies to the objects, canonicalization and context stages, in that
// order, for a scene whose objects are 0 and 1.
inline std::vector<ScriptedReply> TwoObjectSceneReplies(const std::string& context = "Two objects stand on a table.") {
  return {{200, CompletionBody("Object 0: name=first thing; color=red; texture=matte; location=left\n"
                               "Object 1: name=second thing; color=blue; texture=glossy; location=right")},
          {200, CompletionBody("Visual cues: a table seen at an angle.\nConclusion: horizontal")},
          {200, CompletionBody(context)}};
}

class FakeOpenAiServer {
 public:
  struct Received {
    nlohmann::json body;         // null when the body was not JSON
    std::string authorization;   // "" when absent
    std::string path;
    std::chrono::steady_clock::time_point at;
  };

  explicit FakeOpenAiServer(std::vector<ScriptedReply> script = {}) : script_(script.begin(), script.end()) {
    svr_.Post("/v1/chat/completions",
              [this](const httplib::Request& req, httplib::Response& res) { Answer(req, res); });
    port_ = svr_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { svr_.listen_after_bind(); });
    // httplib's stop() is a no-op before the accept loop runs, so wait for it.
    while (!svr_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~FakeOpenAiServer() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    svr_.stop();
    thread_.join();
  }

  std::string BaseUrl() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }
  int port() const { return port_; }
  std::vector<Received> received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  void Answer(const httplib::Request& req, httplib::Response& res) {
    Received r;
    r.at = std::chrono::steady_clock::now();
    r.path = req.path;
    r.authorization = req.get_header_value("Authorization");
    r.body = nlohmann::json::parse(req.body, nullptr, false);
    if (r.body.is_discarded()) r.body = nullptr;
    ScriptedReply reply;
    size_t call = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      received_.push_back(r);
      call = received_.size();
      if (!script_.empty()) {
        reply = script_.front();
        script_.pop_front();
      }
      if (reply.delay_ms > 0)
        wake_.wait_for(lock, std::chrono::milliseconds(reply.delay_ms), [this] { return stopping_; });
    }
    if (!reply.retry_after.empty()) res.set_header("Retry-After", reply.retry_after);
    res.status = reply.status;
    std::string body = reply.body;
    if (body.empty() && reply.status == 200) {
      const auto& messages = r.body.is_object() ? r.body["messages"] : nlohmann::json();
      std::string last = "?";
      if (messages.is_array() && !messages.empty()) {
        const auto& content = messages.back()["content"];
        if (content.is_string()) {
          last = content.get<std::string>();
        } else {  // the text parts, and how many images came with them
          last.clear();
          int images = 0;
          for (const auto& part : content) {
            if (part["type"] == "text") {
              last += part["text"].get<std::string>();
            } else {
              ++images;
            }
          }
          last += " +" + std::to_string(images) + " image(s)";
        }
      }
      body = CompletionBody("echo " + std::to_string(call) + ": " + last);
    }
    res.set_content(body, "application/json");
  }

  httplib::Server svr_;
  int port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::deque<ScriptedReply> script_;
  std::vector<Received> received_;
};

}  // namespace spatialpin::testing

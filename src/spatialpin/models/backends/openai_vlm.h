#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "spatialpin/models/backends/http_transport.h"
#include "spatialpin/models/vlm.h"

namespace spatialpin {

struct OpenAiVlmConfig {
  std::string base_url;  // up to /v1: "https://api.openai.com/v1", "http://localhost:11434/v1"
  std::string model;     // "gpt-4o", "qwen2.5vl:7b", ...
  std::string api_key;   // empty: no Authorization header (Ollama, llama.cpp, vLLM need none)
  HttpRetryOptions http{.timeout_s = 120, .connect_timeout_s = 10};
};

// The OpenAI Chat Completions protocol (POST {base}/chat/completions, no
// streaming), as OpenAI, vLLM, Ollama and llama.cpp's server speak it. Images
// go as base64 data-URL parts after the message's text; a message without
// images sends its text as a plain string, which every server accepts.
// Errors name the backend, the model, the stage and the URL, never the key.
class OpenAiVlm : public Vlm {
 public:
  explicit OpenAiVlm(OpenAiVlmConfig config);
  std::string Name() const override;  // "openai-compatible VLM 'MODEL' at URL"
  std::string Model() const override { return config_.model; }
  VlmReply Complete(const VlmRequest& request) const override;

 private:
  OpenAiVlmConfig config_;
};

// The JSON body OpenAiVlm posts for `request` to `model`.
nlohmann::json ChatCompletionsBody(const std::string& model, const VlmRequest& request);

// The reply in a Chat Completions response body: choices[0].message.content
// (a string or an array of text parts), model, usage, finish_reason. Throws
// spatialpin::Error "`what`: problem" for a body that is not JSON or cut
// short, carries an error object, has no choices or an empty content.
VlmReply ParseChatCompletion(const std::string& body, const std::string& what);

}  // namespace spatialpin

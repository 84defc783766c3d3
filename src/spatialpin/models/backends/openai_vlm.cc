#include "spatialpin/models/backends/openai_vlm.h"

#include <cctype>

#include <fmt/format.h>

#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using nlohmann::json;

// The message of an error object in any of the shapes servers use:
// {"error": {"message": ...}} (OpenAI, llama.cpp, Ollama), {"error": "..."},
// {"object": "error", "message": ...} (older vLLM). Empty when there is none.
std::string ErrorMessage(const json& j) {
  if (!j.is_object()) return "";
  if (j.contains("error") && !j["error"].is_null()) {
    const json& e = j["error"];
    if (e.is_string()) return e.get<std::string>();
    if (e.is_object() && e.contains("message") && e["message"].is_string()) return e["message"].get<std::string>();
    return e.dump();
  }
  if (j.value("object", "") == "error") return j.contains("message") ? j["message"].dump() : j.dump();
  return "";
}

std::string ContentText(const json& content) {
  if (content.is_string()) return content.get<std::string>();
  std::string text;
  if (content.is_array())
    for (const auto& part : content)
      if (part.is_object() && part.value("type", "") == "text" && part.contains("text") && part["text"].is_string())
        text += part["text"].get<std::string>();
  return text;
}

bool Blank(const std::string& s) {
  for (unsigned char c : s)
    if (!std::isspace(c)) return false;
  return true;
}

int TokenCount(const json& usage, const char* key) {
  return usage.is_object() && usage.contains(key) && usage[key].is_number_integer() ? usage[key].get<int>() : 0;
}

}  // namespace

json ChatCompletionsBody(const std::string& model, const VlmRequest& request) {
  json messages = json::array();
  for (const auto& m : request.messages) {
    json content;
    if (m.images.empty()) {
      content = m.text;
    } else {
      content = json::array();
      if (!m.text.empty()) content.push_back({{"type", "text"}, {"text", m.text}});
      for (const auto& image : m.images)
        content.push_back({{"type", "image_url"}, {"image_url", {{"url", ImageDataUrl(image)}}}});
    }
    messages.push_back({{"role", m.role}, {"content", std::move(content)}});
  }
  return {{"model", model},
          {"messages", std::move(messages)},
          {"temperature", request.temperature},
          {"max_tokens", request.max_tokens},
          {"stream", false}};
}

VlmReply ParseChatCompletion(const std::string& body, const std::string& what) {
  json j;
  try {
    j = json::parse(body);
  } catch (const json::parse_error& e) {
    const bool cut_short = e.byte >= body.size() && body.find_first_of("{[") != std::string::npos;
    throw Error(fmt::format("{}: the reply is {}: \"{}\"", what, cut_short ? "truncated JSON" : "not JSON",
                            BodyExcerpt(body)));
  } catch (const json::exception&) {  // out_of_range: a number beyond double ("777e777", found by fuzz/vlm_reply)
    throw Error(fmt::format("{}: the reply is not valid JSON (a number out of range): \"{}\"", what, BodyExcerpt(body)));
  }
  if (const std::string message = ErrorMessage(j); !message.empty())
    throw Error(fmt::format("{}: the server reported an error: {}", what, BodyExcerpt(message)));
  if (!j.is_object() || !j.contains("choices") || !j["choices"].is_array() || j["choices"].empty())
    throw Error(fmt::format("{}: the reply has no choices: \"{}\"", what, BodyExcerpt(body)));
  const json& choice = j["choices"][0];
  if (!choice.is_object() || !choice.contains("message") || !choice["message"].is_object())
    throw Error(fmt::format("{}: choices[0] has no message: \"{}\"", what, BodyExcerpt(body)));
  const json& message = choice["message"];
  VlmReply reply;
  if (choice.contains("finish_reason") && choice["finish_reason"].is_string())
    reply.finish_reason = choice["finish_reason"].get<std::string>();
  if (message.contains("content")) reply.text = ContentText(message["content"]);
  if (Blank(reply.text)) {
    if (message.contains("refusal") && message["refusal"].is_string())
      throw Error(fmt::format("{}: the model refused: {}", what, BodyExcerpt(message["refusal"].get<std::string>())));
    throw Error(fmt::format("{}: the reply's content is empty (finish_reason \"{}\"{})", what, reply.finish_reason,
                            reply.finish_reason == "length" ? "; raise the token limit, --vlm-max-tokens" : ""));
  }
  if (j.contains("model") && j["model"].is_string()) reply.model = j["model"].get<std::string>();
  if (j.contains("usage")) {
    reply.prompt_tokens = TokenCount(j["usage"], "prompt_tokens");
    reply.completion_tokens = TokenCount(j["usage"], "completion_tokens");
  }
  return reply;
}

OpenAiVlm::OpenAiVlm(OpenAiVlmConfig config) : config_(std::move(config)) {
  while (!config_.base_url.empty() && config_.base_url.back() == '/') config_.base_url.pop_back();
  if (config_.base_url.empty()) throw Error("openai-compatible VLM: no base URL given");
  if (!config_.base_url.starts_with("http://") && !config_.base_url.starts_with("https://"))
    throw Error(fmt::format("openai-compatible VLM: base URL '{}' must start with http:// or https://",
                            RedactUrl(config_.base_url)));
  if (config_.model.empty()) throw Error(Name() + ": no model given");
}

std::string OpenAiVlm::Name() const {
  return fmt::format("openai-compatible VLM '{}' at {}", config_.model, RedactUrl(config_.base_url));
}

VlmReply OpenAiVlm::Complete(const VlmRequest& request) const {
  HttpRequest http;
  http.method = "POST";
  http.url = config_.base_url + "/chat/completions";
  http.headers = {"Content-Type: application/json", "Accept: application/json"};
  if (!config_.api_key.empty()) http.headers.push_back("Authorization: Bearer " + config_.api_key);
  http.body = ChatCompletionsBody(config_.model, request)
                  .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // bad UTF-8 -> U+FFFD
  http.secret = config_.api_key;
  const std::string what = fmt::format("{}, stage '{}': POST {}", Name(), request.stage, RedactUrl(http.url));
  const HttpResponse response = SendWithRetries(http, config_.http, what);
  // Redacted before parsing so that an excerpt in an error never holds the key.
  VlmReply reply = ParseChatCompletion(RedactSecret(response.body, config_.api_key), what);
  if (reply.model.empty()) reply.model = config_.model;
  // JSON escapes are decoded by now: redact again so the text never holds the key.
  reply.text = RedactSecret(reply.text, config_.api_key);
  return reply;
}

}  // namespace spatialpin

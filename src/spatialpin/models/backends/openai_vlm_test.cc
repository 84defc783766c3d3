#include "spatialpin/models/backends/openai_vlm.h"

#include <chrono>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/util/expect_error_test.h"

#include "spatialpin/models/backends/fake_openai_server_test.h"  // httplib last

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ErrorOf;
using testing::FakeOpenAiServer;
using testing::ScriptedReply;

// A recognisable key: no error message may ever contain it.
const std::string kKey = "sk-test-DO-NOT-LEAK-4f7a9c2e1b";

OpenAiVlmConfig Config(const FakeOpenAiServer& server, const std::string& key = "") {
  OpenAiVlmConfig c;
  c.base_url = server.BaseUrl();
  c.model = "test-vlm";
  c.api_key = key;
  c.http.timeout_s = 2;
  c.http.connect_timeout_s = 1;
  c.http.max_attempts = 3;
  c.http.backoff_s = 0.01;
  c.http.seed = 3;
  return c;
}

VlmRequest Ask(const std::string& text, const std::string& stage = "objects") {
  VlmRequest r;
  r.stage = stage;
  r.messages.push_back({"user", text, {}});
  return r;
}

std::string Base64Decode(const std::string& b64) {
  std::string out(3 * b64.size() / 4 + 3, '\0');
  const int n = EVP_DecodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(b64.data()), int(b64.size()));
  EXPECT_GE(n, 0) << "not base64";
  const size_t padding = b64.size() - b64.find_last_not_of('=') - 1;
  out.resize(std::max(0, n) - padding);
  return out;
}

// The error a fault gives with the key set; asserts that the key stays out.
std::string FaultError(const std::vector<ScriptedReply>& script, const std::string& stage = "objects") {
  FakeOpenAiServer server(script);
  const OpenAiVlm vlm(Config(server, kKey));
  const std::string e = ErrorOf([&] { vlm.Complete(Ask("hi", stage)); });
  EXPECT_FALSE(e.empty()) << "no error";
  EXPECT_THAT(e, Not(HasSubstr(kKey)));
  EXPECT_THAT(e, Not(HasSubstr("DO-NOT-LEAK")));
  EXPECT_THAT(e, HasSubstr("test-vlm"));
  EXPECT_THAT(e, HasSubstr("stage '" + stage + "'"));
  return e;
}

TEST(Base64, MatchesRfc4648Vectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
}

TEST(OpenAiVlm, SendsModelHistoryImagesAndParameters) {
  FakeOpenAiServer server;
  cv::Mat bgr(6, 9, CV_8UC3);
  cv::randu(bgr, 0, 255);
  const VlmImage png = EncodeVlmImage(bgr);
  const VlmImage jpeg = EncodeVlmImage(bgr, 0, VlmImageFormat::kJpeg);
  VlmRequest r;
  r.stage = "canonicalize";
  r.temperature = 0.2;
  r.max_tokens = 77;
  r.messages = {{"system", "You describe scenes.", {}},
                {"user", "List the objects.", {png, jpeg}},
                {"assistant", "1. mug\n2. box", {}},
                {"user", "From which angle was it shot?", {}}};
  const VlmReply reply = OpenAiVlm(Config(server)).Complete(r);

  const auto got = server.received();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].path, "/v1/chat/completions");
  EXPECT_EQ(got[0].authorization, "") << "no key, no Authorization header";
  const nlohmann::json& body = got[0].body;
  EXPECT_EQ(body["model"], "test-vlm");
  EXPECT_DOUBLE_EQ(body["temperature"].get<double>(), 0.2);
  EXPECT_EQ(body["max_tokens"], 77);
  const auto& m = body["messages"];
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0], nlohmann::json({{"role", "system"}, {"content", "You describe scenes."}}));
  EXPECT_EQ(m[2], nlohmann::json({{"role", "assistant"}, {"content", "1. mug\n2. box"}}));
  EXPECT_EQ(m[3], nlohmann::json({{"role", "user"}, {"content", "From which angle was it shot?"}}));
  EXPECT_EQ(m[1]["role"], "user");
  const auto& parts = m[1]["content"];
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0], nlohmann::json({{"type", "text"}, {"text", "List the objects."}}));
  const std::vector<std::pair<std::string, const VlmImage*>> images = {{"data:image/png;base64,", &png},
                                                                       {"data:image/jpeg;base64,", &jpeg}};
  for (size_t i = 0; i < images.size(); ++i) {
    const auto& part = parts[i + 1];
    EXPECT_EQ(part["type"], "image_url");
    const std::string url = part["image_url"]["url"];
    ASSERT_EQ(url.rfind(images[i].first, 0), 0u) << url.substr(0, 40);
    EXPECT_EQ(Base64Decode(url.substr(images[i].first.size())), images[i].second->bytes);
  }
  // The PNG holds exactly the pixels.
  const std::string png_bytes = Base64Decode(parts[1]["image_url"]["url"].get<std::string>().substr(22));
  const cv::Mat decoded = cv::imdecode(std::vector<uchar>(png_bytes.begin(), png_bytes.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(decoded, bgr, cv::NORM_INF), 0);

  EXPECT_EQ(reply.text, "echo 1: From which angle was it shot?");
  EXPECT_EQ(reply.model, "served-model");
  EXPECT_EQ(reply.prompt_tokens, 11);
  EXPECT_EQ(reply.completion_tokens, 7);
  EXPECT_EQ(reply.finish_reason, "stop");
}

TEST(OpenAiVlm, SendsTheKeyAsBearerOnlyWhenSet) {
  FakeOpenAiServer server;
  OpenAiVlm(Config(server, kKey)).Complete(Ask("a"));
  OpenAiVlm(Config(server)).Complete(Ask("b"));
  const auto got = server.received();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].authorization, "Bearer " + kKey);
  EXPECT_EQ(got[1].authorization, "");
  EXPECT_THAT(OpenAiVlm(Config(server, kKey)).Name(), Not(HasSubstr(kKey)));
}

TEST(OpenAiVlm, TrailingSlashInTheBaseUrlIsIgnored) {
  FakeOpenAiServer server;
  OpenAiVlmConfig c = Config(server);
  c.base_url += "/";
  EXPECT_EQ(OpenAiVlm(c).Complete(Ask("x")).text, "echo 1: x");
}

TEST(OpenAiVlm, RetriesA429HonouringRetryAfter) {
  FakeOpenAiServer server({{429, R"({"error": {"message": "rate limited"}})", "1"}});
  const VlmReply reply = OpenAiVlm(Config(server, kKey)).Complete(Ask("q"));
  EXPECT_EQ(reply.text, "echo 2: q");
  const auto got = server.received();
  ASSERT_EQ(got.size(), 2u);
  // The client's own backoff is about 10 ms; it waited for Retry-After: 1.
  EXPECT_GE(std::chrono::duration<double>(got[1].at - got[0].at).count(), 0.95);
}

TEST(OpenAiVlm, RetriesA500) {
  FakeOpenAiServer server({{500, "upstream hiccup"}});
  EXPECT_EQ(OpenAiVlm(Config(server, kKey)).Complete(Ask("q")).text, "echo 2: q");
  EXPECT_EQ(server.received().size(), 2u);
}

TEST(OpenAiVlm, PersistentUnavailabilityExhaustsTheBudget) {
  FakeOpenAiServer server({{503, "overloaded, come back later"},
                           {503, "overloaded, come back later"},
                           {503, "overloaded, come back later"},
                           {200, ""}});
  OpenAiVlmConfig c = Config(server, kKey);
  // Credentials in the URL must not be printed either.
  c.base_url = "http://someone:url-secret@127.0.0.1:" + std::to_string(server.port()) + "/v1";
  const std::string e = ErrorOf([&] { OpenAiVlm(c).Complete(Ask("q", "context")); });
  EXPECT_EQ(server.received().size(), 3u);
  EXPECT_THAT(e, HasSubstr("openai-compatible VLM 'test-vlm'"));
  EXPECT_THAT(e, HasSubstr("stage 'context'"));
  EXPECT_THAT(e, HasSubstr("http://127.0.0.1:" + std::to_string(server.port()) + "/v1/chat/completions"));
  EXPECT_THAT(e, HasSubstr("HTTP 503"));
  EXPECT_THAT(e, HasSubstr("overloaded, come back later"));
  EXPECT_THAT(e, HasSubstr("gave up after 3 attempts"));
  EXPECT_THAT(e, Not(HasSubstr("url-secret")));
  EXPECT_THAT(e, Not(HasSubstr(kKey)));
}

TEST(OpenAiVlm, ASlowServerTimesOutWithinTheBudget) {
  FakeOpenAiServer server({{200, "", "", 20000}, {200, "", "", 20000}});
  OpenAiVlmConfig c = Config(server, kKey);
  c.http.timeout_s = 0.3;
  c.http.max_attempts = 2;
  const auto start = std::chrono::steady_clock::now();
  const std::string e = ErrorOf([&] { OpenAiVlm(c).Complete(Ask("q")); });
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_THAT(e, HasSubstr("timed out after 0.3 s"));
  EXPECT_THAT(e, HasSubstr("2 attempts"));
  EXPECT_THAT(e, Not(HasSubstr(kKey)));
  // Two 0.3 s attempts and a short backoff, far from the server's 20 s.
  EXPECT_LT(elapsed, 5.0);
}

TEST(OpenAiVlm, ServerDownIsAConnectionError) {
  std::string url;
  {
    FakeOpenAiServer gone;
    url = gone.BaseUrl();
  }
  OpenAiVlmConfig c;
  c.base_url = url;
  c.model = "test-vlm";
  c.api_key = kKey;
  c.http.max_attempts = 2;
  c.http.backoff_s = 0.01;
  const std::string e = ErrorOf([&] { OpenAiVlm(c).Complete(Ask("q")); });
  EXPECT_THAT(e, HasSubstr("connection failed"));
  EXPECT_THAT(e, Not(HasSubstr(kKey)));
}

TEST(OpenAiVlm, BadRepliesAreClearErrors) {
  EXPECT_THAT(FaultError({{200, R"({"choices": [{"message": {"role": "assistant", "content": "ha)"}}),
              HasSubstr("truncated JSON"));
  EXPECT_THAT(FaultError({{200, "<html>502 Bad Gateway</html>"}}), HasSubstr("not JSON"));
  EXPECT_THAT(FaultError({{200, R"({"id": "x", "choices": []})"}}), HasSubstr("no choices"));
  EXPECT_THAT(FaultError({{200, R"({"error": {"message": "model not loaded", "type": "server_error"}})"}}),
              HasSubstr("the server reported an error: model not loaded"));
  EXPECT_THAT(FaultError({{200, R"({"object": "error", "message": "bad image", "code": 400})"}}),
              HasSubstr("bad image"));
  EXPECT_THAT(FaultError({{200, R"({"choices": [{"message": {"content": null, "refusal": "I cannot help"}}]})"}}),
              HasSubstr("refused: I cannot help"));
  EXPECT_THAT(FaultError({{200, R"({"choices": [{"message": {"content": ""}, "finish_reason": "length"}]})"}}),
              HasSubstr("--vlm-max-tokens"));
  // A client error is not retried and keeps the server's explanation.
  const std::string e = FaultError({{400, R"({"error": {"message": "image_url is not supported by this model"}})"}});
  EXPECT_THAT(e, HasSubstr("HTTP 400"));
  EXPECT_THAT(e, HasSubstr("image_url is not supported"));
}

TEST(OpenAiVlm, AKeyEchoedByTheServerIsRedacted) {
  // Some proxies echo the request headers; the key sits across the 200-character excerpt boundary too.
  const std::string echoed = "invalid credentials: Authorization: Bearer " + kKey;
  FaultError({{401, echoed}});
  FaultError({{401, std::string(190, ' ') + kKey}});
  FaultError({{200, nlohmann::json({{"error", {{"message", echoed}}}}).dump()}});
  FaultError({{200, std::string(185, ' ') + "oops " + kKey}});
}

TEST(ParseChatCompletion, ANumberBeyondDoubleIsAnErrorNamingTheReply) {
  // Found by fuzz/vlm_reply: nlohmann's out_of_range escaped as an internal error.
  for (const char* body : {"777e777", R"({"choices": [{"message": {"content": "x"}}], "usage": {"total_tokens": 1e999}})"})
    EXPECT_THAT(ErrorOf([&] { ParseChatCompletion(body, "test backend"); }),
                HasSubstr("test backend: the reply is not valid JSON (a number out of range)"));
}

TEST(ParseChatCompletion, ReadsTheShapesRealServersSend) {
  // llama.cpp's server: extra timing fields, content as a string.
  const VlmReply llama = ParseChatCompletion(
      R"({"choices":[{"finish_reason":"stop","index":0,"message":{"role":"assistant","content":"A mug."}}],
          "created":1700000000,"model":"gpt-3.5-turbo","object":"chat.completion",
          "usage":{"completion_tokens":3,"prompt_tokens":40,"total_tokens":43},
          "timings":{"prompt_n":40,"predicted_n":3}})",
      "t");
  EXPECT_EQ(llama.text, "A mug.");
  EXPECT_EQ(llama.prompt_tokens, 40);
  // Content as an array of parts: the text parts joined.
  const VlmReply parts = ParseChatCompletion(
      R"({"model":"m","choices":[{"message":{"role":"assistant","content":[
          {"type":"text","text":"Left: "},{"type":"text","text":"the box."}]}}]})",
      "t");
  EXPECT_EQ(parts.text, "Left: the box.");
  EXPECT_EQ(parts.completion_tokens, 0);
  // vLLM with a reasoning parser: content beside reasoning_content, usage with nulls.
  const VlmReply vllm = ParseChatCompletion(
      R"({"model":"Qwen/Qwen2.5-VL-7B-Instruct","choices":[{"index":0,"message":{"role":"assistant",
          "reasoning_content":"thinking","content":"It is tilted.","tool_calls":[]},"logprobs":null,
          "finish_reason":"stop","stop_reason":null}],"usage":{"prompt_tokens":9,"completion_tokens":4,
          "prompt_tokens_details":null}})",
      "t");
  EXPECT_EQ(vllm.text, "It is tilted.");
  EXPECT_EQ(vllm.model, "Qwen/Qwen2.5-VL-7B-Instruct");
  EXPECT_EQ(vllm.completion_tokens, 4);
  // Ollama: "error": null is not an error.
  EXPECT_EQ(ParseChatCompletion(R"({"error":null,"choices":[{"message":{"content":"yes"}}]})", "t").text, "yes");
}

}  // namespace
}  // namespace spatialpin

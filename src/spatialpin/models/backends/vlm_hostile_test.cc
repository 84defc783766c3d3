// Hostile VLM servers and settings (issue 16): the key never reaches a reply,
// message or cassette in any encoding, a huge body is refused rather than
// held, only http(s) URLs are fetched, and a tiny timeout is still a timeout.

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <openssl/evp.h>

#include "spatialpin/models/backends/http_transport.h"
#include "spatialpin/models/backends/openai_vlm.h"
#include "spatialpin/models/backends/vlm_cassette.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/expect_error_test.h"

#include "spatialpin/models/backends/fake_openai_server_test.h"  // httplib last

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::CompletionBody;
using testing::ErrorOf;
using testing::FakeOpenAiServer;

const std::string kKey = "sk-test-DO-NOT-LEAK-4f7a9c2e1b";

OpenAiVlmConfig Config(const std::string& base_url) {
  OpenAiVlmConfig c;
  c.base_url = base_url;
  c.model = "test-vlm";
  c.api_key = kKey;
  c.http.timeout_s = 2;
  c.http.connect_timeout_s = 1;
  c.http.max_attempts = 2;
  c.http.backoff_s = 0.01;
  return c;
}

VlmRequest Ask() {
  VlmRequest r;
  r.stage = "objects";
  r.messages.push_back({"user", "hi", {}});
  return r;
}

std::string JsonEscapedEveryChar(const std::string& s) {
  std::string out;
  for (const char c : s) out += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
  return out;
}

void ExpectNoKey(const std::string& text) {
  EXPECT_THAT(text, Not(HasSubstr(kKey)));
  EXPECT_THAT(text, Not(HasSubstr("DO-NOT-LEAK")));
}

TEST(VlmHostile, AJsonEscapedKeyInTheReplyIsRedactedOnceDecoded) {
  // The body is written by hand: \u escapes only survive in the raw JSON.
  const std::string body = R"({"choices": [{"message": {"role": "assistant", "content": "your key is )" +
                           JsonEscapedEveryChar(kKey) + R"(, mixed: sk-test-\u0044O-NOT-LEAK-4f7a9c2e1b"}}]})";
  FakeOpenAiServer server({{200, body}});
  const VlmReply reply = OpenAiVlm(Config(server.BaseUrl())).Complete(Ask());
  ExpectNoKey(reply.text);
  EXPECT_THAT(reply.text, HasSubstr("your key is [redacted], mixed: [redacted]"));
}

TEST(VlmHostile, ARecordedCassetteNeverHoldsAnEscapedKey) {
  const std::string body = R"({"choices": [{"message": {"role": "assistant", "content": "echo )" +
                           JsonEscapedEveryChar(kKey) + R"("}}]})";
  FakeOpenAiServer server({{200, body}});
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("sp_vlm_hostile_cassette_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RecordingVlm(std::make_unique<OpenAiVlm>(Config(server.BaseUrl())), dir).Complete(Ask());
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    const std::string bytes = ReadFileBytes(e.path());
    ExpectNoKey(bytes);
    EXPECT_THAT(bytes, Not(HasSubstr(JsonEscapedEveryChar(kKey).substr(0, 30))));
    EXPECT_THAT(bytes, HasSubstr("echo [redacted]"));
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(VlmHostile, AnEscapedKeyInAnErrorIsRedacted) {
  const std::string body = R"({"error": {"message": "bad key )" + JsonEscapedEveryChar(kKey) + R"("}})";
  FakeOpenAiServer server({{401, body}});
  const std::string e = ErrorOf([&] { OpenAiVlm(Config(server.BaseUrl())).Complete(Ask()); });
  EXPECT_THAT(e, HasSubstr("HTTP 401"));
  ExpectNoKey(e);
  EXPECT_THAT(e, Not(HasSubstr(JsonEscapedEveryChar(kKey).substr(0, 60))));
}

TEST(VlmHostile, RedactSecretDecodesUrlAndBase64Forms) {
  std::string url_encoded;
  for (const char c : kKey) url_encoded += fmt::format("%{:02X}", static_cast<unsigned char>(c));
  EXPECT_EQ(RedactSecret("k=" + url_encoded + "&x", kKey), "k=[redacted]&x");
  EXPECT_EQ(RedactSecret("k=sk-test-DO%2dNOT-LEAK-4f7a9c2e1b", kKey), "k=[redacted]");
  // "Bearer <key>" in base64 (as in an echoed Basic auth header) at every alignment.
  for (const std::string prefix : {"", "a", "ab"}) {
    const std::string plain = prefix + kKey + "xyz";
    std::string b64(4 * ((plain.size() + 2) / 3) + 1, '\0');
    b64.resize(EVP_EncodeBlock(reinterpret_cast<unsigned char*>(b64.data()),
                               reinterpret_cast<const unsigned char*>(plain.data()), int(plain.size())));
    const std::string redacted = RedactSecret("auth " + b64, kKey);
    EXPECT_THAT(redacted, HasSubstr("[redacted]")) << prefix;
    EXPECT_LT(redacted.size(), b64.size()) << prefix;
  }
  EXPECT_EQ(RedactSecret("nothing secret here", kKey), "nothing secret here");
}

TEST(VlmHostile, AHugeBodyIsRefusedNotHeld) {
  // Just over the 64 MB cap: refused once the cap is passed, not held whole.
  FakeOpenAiServer server({{200, CompletionBody(std::string((64u << 20) + 1000, 'x'))}});
  OpenAiVlmConfig c = Config(server.BaseUrl());
  c.http.timeout_s = 120;  // 64 MB on a loaded machine: the cap, not the timeout, must end it
  c.http.max_attempts = 1;
  const std::string e = ErrorOf([&] { OpenAiVlm(c).Complete(Ask()); });
  EXPECT_THAT(e, HasSubstr("the reply body is over 64 MB"));
  ExpectNoKey(e);
}

TEST(VlmHostile, OnlyHttpUrlsAreFetched) {
  EXPECT_THAT(ErrorOf([] { OpenAiVlm(Config("file:///etc")); }), HasSubstr("must start with http:// or https://"));
  HttpRequest r;
  r.url = "file:///etc/passwd";
  const std::string e = ErrorOf([&] { SendWithRetries(r, {}, "probe"); });
  EXPECT_THAT(e, HasSubstr("only http:// and https:// URLs are allowed"));
  EXPECT_THAT(e, Not(HasSubstr("root:")));
}

TEST(VlmHostile, ASubMillisecondTimeoutStillTimesOut) {
  // 0.4 ms once rounded to 0 ms, which libcurl reads as no timeout at all.
  FakeOpenAiServer server({{200, "", "", 20000}, {200, "", "", 20000}});
  OpenAiVlmConfig c = Config(server.BaseUrl());
  c.http.timeout_s = 0.0004;
  const auto start = std::chrono::steady_clock::now();
  const std::string e = ErrorOf([&] { OpenAiVlm(c).Complete(Ask()); });
  EXPECT_THAT(e, HasSubstr("timed out"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));  // far from the server's 20 s
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/models/backends/vlm_cassette.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/models/backends/openai_vlm.h"
#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/sha256.h"
#include "spatialpin/util/temp_dir_test.h"

#include "spatialpin/models/backends/fake_openai_server_test.h"  // httplib last

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::ErrorOf;
using testing::FakeOpenAiServer;

const std::string kKey = "sk-cassette-KEY-must-stay-out-93b1";

std::unique_ptr<Vlm> Client(const FakeOpenAiServer& server, const std::string& key = kKey) {
  OpenAiVlmConfig c;
  c.base_url = server.BaseUrl();
  c.model = "test-vlm";
  c.api_key = key;
  c.http.timeout_s = 2;
  c.http.max_attempts = 1;
  return std::make_unique<OpenAiVlm>(c);
}

VlmImage Image(int seed) {
  cv::Mat m(5, 7, CV_8UC3);
  cv::theRNG().state = seed;
  cv::randu(m, 0, 255);
  return EncodeVlmImage(m);
}

// A three-stage conversation whose later stages carry the earlier turns.
std::vector<VlmRequest> Conversation() {
  VlmRequest objects{"objects", {{"system", "Be brief.", {}}, {"user", "Which objects?", {Image(1)}}}, 0, 256};
  VlmRequest angle = objects;
  angle.stage = "canonicalize";
  angle.messages.push_back({"assistant", "a mug, a box", {}});
  angle.messages.push_back({"user", "Shot angle?", {}});
  VlmRequest answer = angle;
  answer.stage = "answer";
  answer.temperature = 0.3;
  answer.messages.push_back({"assistant", "horizontal", {}});
  answer.messages.push_back({"user", "Is the mug left of the box?", {Image(2)}});
  return {objects, angle, answer};
}

TEST(VlmRequestHash, IsSha256OfTheCanonicalJson) {
  const VlmRequest r{"objects", {{"user", "hi", {{"image/png", "abc"}}}}, 0.5, 10};
  const std::string canonical =
      R"({"max_tokens":10,"messages":[{"images":[{"bytes":3,"mime":"image/png","sha256":")" + Sha256Hex("abc") +
      R"("}],"role":"user","text":"hi"}],"model":"m","temperature":0.5})";
  EXPECT_EQ(VlmRequestHash("m", r), Sha256Hex(canonical));
  EXPECT_EQ(CassettePath("/c", "objects", VlmRequestHash("m", r)),
            fs::path("/c") / ("objects-" + Sha256Hex(canonical).substr(0, 16) + ".json"));
}

TEST(VlmRequestHash, ChangesWithEveryPartOfTheRequestButNotTheStage) {
  const VlmRequest base{"objects", {{"user", "hi", {{"image/png", "abc"}}}, {"assistant", "yo", {}}}, 0.5, 10};
  const std::string h = VlmRequestHash("m", base);
  EXPECT_EQ(h.size(), 64u);
  VlmRequest r = base;
  r.stage = "other";
  EXPECT_EQ(VlmRequestHash("m", r), h);
  EXPECT_NE(VlmRequestHash("m2", base), h);
  r = base;
  r.messages[0].images[0].bytes = "abd";
  EXPECT_NE(VlmRequestHash("m", r), h);
  r = base;
  r.messages[0].images[0].mime = "image/jpeg";
  EXPECT_NE(VlmRequestHash("m", r), h);
  r = base;
  std::swap(r.messages[0], r.messages[1]);
  EXPECT_NE(VlmRequestHash("m", r), h);
  r = base;
  r.messages[1].role = "user";
  EXPECT_NE(VlmRequestHash("m", r), h);
  r = base;
  r.temperature = 0.50001;
  EXPECT_NE(VlmRequestHash("m", r), h);
  r = base;
  r.max_tokens = 11;
  EXPECT_NE(VlmRequestHash("m", r), h);
}

class VlmCassette : public testing::TempDirTest {};

TEST_F(VlmCassette, RecordThenReplayWithTheServerGone) {
  const auto requests = Conversation();
  std::vector<VlmReply> recorded;
  {
    FakeOpenAiServer server;
    const RecordingVlm recorder(Client(server), dir_ / "tape");
    EXPECT_EQ(recorder.Model(), "test-vlm");
    for (const auto& r : requests) recorded.push_back(recorder.Complete(r));
    EXPECT_EQ(server.received().size(), 3u);
  }
  const ReplayVlm replay(dir_ / "tape");
  EXPECT_EQ(replay.Model(), "test-vlm");
  for (size_t i = 0; i < requests.size(); ++i) {
    const VlmReply again = replay.Complete(requests[i]);
    EXPECT_EQ(again.text, recorded[i].text);
    EXPECT_EQ(again.model, recorded[i].model);
    EXPECT_EQ(again.prompt_tokens, recorded[i].prompt_tokens);
    EXPECT_EQ(again.completion_tokens, recorded[i].completion_tokens);
    EXPECT_EQ(again.finish_reason, recorded[i].finish_reason);
  }
  EXPECT_EQ(recorded[2].text, "echo 3: Is the mug left of the box? +1 image(s)");

  // One file per request, named by stage and hash; images stored as hashes, never the key.
  const fs::path file = CassettePath(dir_ / "tape", "answer", VlmRequestHash("test-vlm", requests[2]));
  ASSERT_TRUE(fs::exists(file)) << file;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "tape"), fs::directory_iterator()), 3);
  const std::string text = ReadFileBytes(file);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["stage"], "answer");
  EXPECT_EQ(j["request"]["messages"].size(), 6u);
  EXPECT_EQ(j["request"]["messages"][5]["images"][0]["sha256"], Sha256Hex(Image(2).bytes));
  EXPECT_EQ(j["reply"]["text"], recorded[2].text);
  EXPECT_THAT(text, Not(HasSubstr(Base64Encode(Image(2).bytes))));
  EXPECT_THAT(text, Not(HasSubstr(kKey)));
}

TEST_F(VlmCassette, TheHashIgnoresKeyAndServer) {
  FakeOpenAiServer a, b;
  const auto r = Conversation()[0];
  RecordingVlm(Client(a, "key-one"), dir_ / "one").Complete(r);
  RecordingVlm(Client(b, ""), dir_ / "two").Complete(r);
  const std::string name = CassettePath("", "objects", VlmRequestHash("test-vlm", r)).string();
  EXPECT_TRUE(fs::exists(dir_ / "one" / name));
  EXPECT_TRUE(fs::exists(dir_ / "two" / name));
}

TEST_F(VlmCassette, AnUnknownRequestNamesStageAndHashAndSaysToRecord) {
  {
    FakeOpenAiServer server;
    RecordingVlm(Client(server), dir_).Complete(Conversation()[0]);
  }
  VlmRequest changed = Conversation()[1];
  changed.messages.back().text = "Shot angle, please?";
  const std::string e = ErrorOf([&] { ReplayVlm(dir_).Complete(changed); });
  EXPECT_THAT(e, HasSubstr("stage 'canonicalize'"));
  EXPECT_THAT(e, HasSubstr(VlmRequestHash("test-vlm", changed)));
  EXPECT_THAT(e, HasSubstr("--vlm-record"));
  // Another model is another request.
  EXPECT_THAT(ErrorOf([&] { ReplayVlm(dir_, "gpt-4o").Complete(Conversation()[0]); }), HasSubstr("no cassette"));
}

TEST_F(VlmCassette, AFailedRequestRecordsNothing) {
  FakeOpenAiServer server({{400, R"({"error": {"message": "nope"}})"}});
  EXPECT_THAT(ErrorOf([&] { RecordingVlm(Client(server), dir_ / "tape").Complete(Conversation()[0]); }),
              HasSubstr("HTTP 400"));
  EXPECT_FALSE(fs::exists(dir_ / "tape") && !fs::is_empty(dir_ / "tape"));
}

TEST_F(VlmCassette, BadFoldersAndFilesAreClearErrors) {
  testing::ExpectErrorNaming([&] { ReplayVlm(dir_ / "missing"); }, dir_ / "missing", "not a folder of cassettes");
  WriteFileAtomic(dir_ / "objects-0000000000000000.json", "{\"format\": ");
  testing::ExpectErrorNaming([&] { ReplayVlm{dir_}; }, dir_ / "objects-0000000000000000.json", "not valid JSON");
  fs::remove(dir_ / "objects-0000000000000000.json");

  FakeOpenAiServer server;
  RecordingVlm(Client(server), dir_).Complete(Conversation()[0]);
  OpenAiVlmConfig other;
  other.base_url = server.BaseUrl();
  other.model = "other-vlm";
  RecordingVlm(std::make_unique<OpenAiVlm>(other), dir_).Complete(Conversation()[0]);
  EXPECT_THAT(ErrorOf([&] { ReplayVlm{dir_}; }), HasSubstr("choose one with --vlm-model"));
  EXPECT_EQ(ReplayVlm(dir_, "other-vlm").Complete(Conversation()[0]).text,
            "echo 2: Which objects? +1 image(s)");

  // A cassette renamed to another request's name is caught by its stored hash.
  const VlmRequest r = Conversation()[1];
  fs::copy_file(CassettePath(dir_, "objects", VlmRequestHash("test-vlm", Conversation()[0])),
                CassettePath(dir_, "canonicalize", VlmRequestHash("test-vlm", r)));
  EXPECT_THAT(ErrorOf([&] { ReplayVlm(dir_, "test-vlm").Complete(r); }), HasSubstr("record it again"));
}

}  // namespace
}  // namespace spatialpin

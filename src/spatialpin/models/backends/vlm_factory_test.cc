#include "spatialpin/models/registry.h"

#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

#include "spatialpin/models/backends/fake_openai_server_test.h"  // httplib last

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;
using testing::FakeOpenAiServer;

EnvLookup Env(std::map<std::string, std::string> vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    const auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

VlmRequest Ask(const std::string& text) { return {"objects", {{"user", text, {}}}, 0, 100}; }

TEST(MakeVlm, NamesTheMissingSetting) {
  EXPECT_THAT(ErrorOf([] { MakeVlm({}, Env({})); }), HasSubstr("SPATIALPIN_VLM_BASE_URL"));
  EXPECT_THAT(ErrorOf([] { MakeVlm({}, Env({{"SPATIALPIN_VLM_BASE_URL", "http://127.0.0.1:1/v1"}})); }),
              HasSubstr("SPATIALPIN_VLM_MODEL"));
  VlmOptions both;
  both.record_dir = "a";
  both.replay_dir = "b";
  EXPECT_THAT(ErrorOf([&] { MakeVlm(both, Env({})); }), HasSubstr("choose one"));
}

TEST(MakeVlm, FlagsOverrideTheEnvironmentAndTheKeyComesFromIt) {
  FakeOpenAiServer server;
  VlmOptions o;
  o.base_url = server.BaseUrl();  // the environment's URL is dead
  o.model = "flag-model";
  const auto env = Env({{"SPATIALPIN_VLM_BASE_URL", "http://127.0.0.1:1/v1"},
                        {"SPATIALPIN_VLM_MODEL", "env-model"},
                        {"SPATIALPIN_VLM_API_KEY", "sp-key"},
                        {"OPENAI_API_KEY", "openai-key"}});
  EXPECT_EQ(MakeVlm(o, env)->Complete(Ask("a")).text, "echo 1: a");
  MakeVlm({}, Env({{"SPATIALPIN_VLM_BASE_URL", server.BaseUrl()},
                   {"SPATIALPIN_VLM_MODEL", "env-model"},
                   {"OPENAI_API_KEY", "openai-key"}}))
      ->Complete(Ask("b"));
  MakeVlm(o, Env({}))->Complete(Ask("c"));
  const auto got = server.received();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].body["model"], "flag-model");
  EXPECT_EQ(got[0].authorization, "Bearer sp-key");
  EXPECT_EQ(got[1].body["model"], "env-model");
  EXPECT_EQ(got[1].authorization, "Bearer openai-key");
  EXPECT_EQ(got[2].authorization, "");
}

TEST(MakeVlm, OverridesApplyToEveryRequest) {
  FakeOpenAiServer server;
  VlmOptions o;
  o.base_url = server.BaseUrl();
  o.model = "m";
  o.temperature = 0.7;
  o.max_tokens = 42;
  o.max_image_side = 20;
  cv::Mat big(50, 80, CV_8UC3, cv::Scalar(10, 200, 30));
  VlmRequest r = Ask("look");
  r.messages[0].images = {EncodeVlmImage(big), EncodeVlmImage(big, 60, VlmImageFormat::kJpeg)};
  MakeVlm(o, Env({}))->Complete(r);
  const auto got = server.received();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_DOUBLE_EQ(got[0].body["temperature"].get<double>(), 0.7);
  EXPECT_EQ(got[0].body["max_tokens"], 42);
  const auto& parts = got[0].body["messages"][0]["content"];
  ASSERT_EQ(parts.size(), 3u);
  const std::string png_url = parts[1]["image_url"]["url"];
  const std::string jpeg_url = parts[2]["image_url"]["url"];
  EXPECT_EQ(png_url.rfind("data:image/png;base64,", 0), 0u);
  EXPECT_EQ(jpeg_url.rfind("data:image/jpeg;base64,", 0), 0u);
  EXPECT_EQ(png_url, ImageDataUrl(EncodeVlmImage(big, 20)));  // 80x50 -> 20x13
}

TEST(VlmImage, ShrinksToTheMaxSideKeepingTheAspect) {
  cv::Mat m(30, 120, CV_8UC4, cv::Scalar(1, 2, 3, 255));
  const VlmImage png = EncodeVlmImage(m, 40);
  const cv::Mat back = cv::imdecode(std::vector<uchar>(png.bytes.begin(), png.bytes.end()), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(back.size(), cv::Size(40, 10));
  EXPECT_EQ(back.channels(), 4);
  EXPECT_EQ(EncodeVlmImage(m, 0, VlmImageFormat::kJpeg).mime, "image/jpeg");
  EXPECT_EQ(ShrinkVlmImage(png, 40, "x").bytes, png.bytes);  // already small enough: untouched
  EXPECT_THAT(ErrorOf([] { EncodeVlmImage(cv::Mat()); }), HasSubstr("empty"));
  EXPECT_THAT(ErrorOf([] { EncodeVlmImage(cv::Mat(4, 4, CV_32F)); }), HasSubstr("8-bit"));
  EXPECT_THAT(ErrorOf([] { ShrinkVlmImage({"image/png", "not a png"}, 8, "stage 'objects' image 1"); }),
              HasSubstr("stage 'objects' image 1"));
}

class MakeVlmCassettes : public testing::TempDirTest {};

TEST_F(MakeVlmCassettes, RecordsAndReplaysWithoutTheEnvironment) {
  VlmOptions o;
  o.temperature = 0.4;
  o.record_dir = (dir_ / "tape").string();
  std::string recorded;
  {
    FakeOpenAiServer server;
    recorded = MakeVlm(o, Env({{"SPATIALPIN_VLM_BASE_URL", server.BaseUrl()}, {"SPATIALPIN_VLM_MODEL", "m"}}))
                   ->Complete(Ask("q"))
                   .text;
  }
  o.record_dir.clear();
  o.replay_dir = (dir_ / "tape").string();
  const EnvLookup no_env = [](const std::string& name) -> std::optional<std::string> {
    ADD_FAILURE() << "replay read " << name;
    return std::nullopt;
  };
  EXPECT_EQ(MakeVlm(o, no_env)->Complete(Ask("q")).text, recorded);
  // The temperature override is part of what was recorded.
  o.temperature.reset();
  EXPECT_THAT(ErrorOf([&] { MakeVlm(o, no_env)->Complete(Ask("q")); }), HasSubstr("no cassette"));
}

}  // namespace
}  // namespace spatialpin

// A robot camera's RGB-D frame with no boxes: `scene` finds the objects on the
// support plane, and with a VLM (a real OpenAI-compatible server on loopback)
// names them from the numbered marks.

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/temp_dir_test.h"
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib

namespace spatialpin {
namespace {
namespace fs = std::filesystem;
using spatialpin::testing::CompletionBody;
using spatialpin::testing::FakeOpenAiServer;
using spatialpin::testing::Quote;
using spatialpin::testing::RunCli;
using spatialpin::testing::ScriptedReply;
using spatialpin::testing::TwoObjectSceneReplies;
using ::testing::HasSubstr;

class ProposalsFlow : public spatialpin::testing::TempDirTest {
 protected:
  // A synth frame with only its image, depth and camera.
  fs::path BareFrame() {
    EXPECT_EQ(RunCli("synth --scenes 1 --seed 4 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code, 0);
    const fs::path frame = dir_ / "synth" / "scene_0000";
    for (const char* gone : {"objects.json", "masks", "masks_amodal", "meshes"}) fs::remove_all(frame / gone);
    return frame;
  }
  nlohmann::json Objects(const fs::path& out) {
    std::ifstream in(out / "scene.json");
    return nlohmann::json::parse(in).at("objects");
  }
};

TEST_F(ProposalsFlow, WithoutAVlmTheObjectsAreNumbered) {
  const fs::path frame = BareFrame();
  const auto r = RunCli("scene " + Quote(frame) + " -o " + Quote(dir_ / "out"), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json objects = Objects(dir_ / "out");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0]["name"], "object 0");
  EXPECT_EQ(objects[1]["name"], "object 1");
  EXPECT_EQ(objects[0]["status"], "ok");
}

TEST_F(ProposalsFlow, WithAVlmEachNumberedRegionIsNamed) {
  const fs::path frame = BareFrame();
  std::vector<ScriptedReply> script = {{200, CompletionBody("Region 0: first thing\nRegion 1: second thing")}};
  for (const ScriptedReply& s : TwoObjectSceneReplies()) script.push_back(s);
  FakeOpenAiServer server(script);
  const auto r = RunCli("scene " + Quote(frame) + " -o " + Quote(dir_ / "out") + " --vlm-base-url " + server.BaseUrl() +
                            " --vlm --vlm-model test-model",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json objects = Objects(dir_ / "out");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0]["name"], "first thing");
  EXPECT_EQ(objects[1]["name"], "second thing");
  const auto received = server.received();
  ASSERT_GE(received.size(), 2u);
  EXPECT_THAT(received[0].body["messages"].back()["content"][0]["text"].get<std::string>(),
              HasSubstr("Region <number>: <name>"));
}

}  // namespace
}  // namespace spatialpin

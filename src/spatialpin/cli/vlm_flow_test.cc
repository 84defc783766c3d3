// The progressive-prompting flow from the command line, against a real
// OpenAI-compatible server on loopback: record a run, replay it offline.

#include <cmath>
#include <filesystem>
#include <string>

#include <Eigen/Core>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/file_bytes.h"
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

class VlmFlow : public spatialpin::testing::TempDirTest {};

TEST_F(VlmFlow, AskRecordsThenReplaysOffline) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 4 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code, 0);
  const fs::path frame = dir_ / "synth" / "scene_0000";
  const std::string question = "How far apart are object 0 and object 1?";
  std::vector<ScriptedReply> script = TwoObjectSceneReplies("Two objects stand on a table, side by side.");
  script.push_back({200, CompletionBody("Answer: about 30 cm\nReasoning: their centres are 30 cm apart in the context.")});
  const std::string common = " --answerer vlm --json -q " + Quote(question) + " ";
  {
    FakeOpenAiServer server(script);
    const auto r = RunCli("ask " + Quote(frame) + common + "--vlm-base-url " + server.BaseUrl() +
                              " --vlm-model test-model --vlm-record " + Quote(dir_ / "cassette"),
                          dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j[0]["answer"], "about 30 cm");
    EXPECT_NEAR(j[0]["value_si"].get<double>(), 0.30, 1e-9);
    EXPECT_THAT(j[0]["evidence"].get<std::string>(), HasSubstr("30 cm apart"));
    // The four stages in order, each carrying the ones before it.
    const auto received = server.received();
    ASSERT_EQ(received.size(), 4u);
    for (size_t i = 1; i < received.size(); ++i)
      EXPECT_EQ(received[i].body["messages"].size(), received[i - 1].body["messages"].size() + 2) << i;
    EXPECT_EQ(received[0].body["model"], "test-model");
    EXPECT_THAT(received[3].body["messages"].back().dump(), HasSubstr("How far apart"));
    EXPECT_THAT(received[0].body["messages"].dump(), HasSubstr("data:image/png;base64,"));
  }
  // Offline: the same command from the cassette, and an unrecorded question fails naming its stage.
  const auto replay = RunCli("ask " + Quote(frame) + common + "--vlm-replay " + Quote(dir_ / "cassette"), dir_);
  ASSERT_EQ(replay.code, 0) << replay.err;
  EXPECT_EQ(nlohmann::json::parse(replay.out)[0]["answer"], "about 30 cm");
  const auto unknown = RunCli("ask " + Quote(frame) + " --answerer vlm -q 'Is object 0 tilted?' --vlm-replay " +
                                  Quote(dir_ / "cassette"),
                              dir_);
  EXPECT_EQ(unknown.code, 1);
  EXPECT_THAT(unknown.err, HasSubstr("answer"));
  EXPECT_THAT(unknown.err, HasSubstr("--vlm-record"));
  // `scene --vlm` replays the first three stages and writes the context paragraph.
  const auto scene = RunCli("scene " + Quote(frame) + " --vlm --vlm-replay " + Quote(dir_ / "cassette") + " -o " +
                                Quote(dir_ / "scene"),
                            dir_);
  ASSERT_EQ(scene.code, 0) << scene.err;
  EXPECT_EQ(ReadFileBytes(dir_ / "scene" / "vlm_context.txt"), "Two objects stand on a table, side by side.\n");
  EXPECT_TRUE(fs::exists(dir_ / "scene" / "vlm_transcript.json"));
}

// A camera pitched 36 degrees down at the table, and a VLM that calls the
// shot "horizontal": the support plane still defines up (planning treats the
// table as a floor at constant height), and the scene records both.
TEST_F(VlmFlow, AShotAngleCannotTiltTheGravityFrameOfASupportPlane) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 1 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code, 0);
  const fs::path frame = dir_ / "synth" / "scene_0000";
  const nlohmann::json gt = nlohmann::json::parse(ReadFileBytes(frame / "gt.json"));
  ASSERT_GT(gt["pitch_deg"].get<double>(), 30.0);
  FakeOpenAiServer server(TwoObjectSceneReplies());  // its shot angle: horizontal
  const auto r = RunCli("scene " + Quote(frame) + " -o " + Quote(dir_ / "scene") + " --vlm --vlm-base-url " +
                            server.BaseUrl() + " --vlm-model test-model --icosphere-level 1",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json scene = nlohmann::json::parse(ReadFileBytes(dir_ / "scene" / "scene.json"));
  EXPECT_EQ(scene["frame_source"], "support-plane (shot angle: horizontal)");
  // World up in camera coordinates: the third row of camera_from_world, i.e. of world_from_camera's rotation.
  Eigen::Vector3d up_est, up_gt;
  for (int i = 0; i < 3; ++i) {
    up_est[i] = scene["world_from_camera"]["matrix"][2][i].get<double>();
    up_gt[i] = gt["world_from_camera"]["matrix"][2][i].get<double>();
  }
  EXPECT_GT(up_est.normalized().dot(up_gt.normalized()), std::cos(1.0 * M_PI / 180));
}

}  // namespace
}  // namespace spatialpin

// `spatialpin stack --policy vlm` against a real OpenAI-compatible server on
// loopback: the VLM's grip, grasp and drop heights drive the same planner as
// the direct policy's flags.

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/temp_dir_test.h"

#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib

namespace spatialpin {
namespace {
namespace fs = std::filesystem;
using spatialpin::testing::CompletionBody;
using spatialpin::testing::FakeOpenAiServer;
using spatialpin::testing::Quote;
using spatialpin::testing::RunCli;
using ::testing::HasSubstr;

class StackCommand : public spatialpin::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    ASSERT_EQ(RunCli("synth --scenes 1 --seed 3 --min-objects 3 --max-objects 3 --width 320 --height 240 -o " +
                         Quote(dir_ / "synth"),
                     dir_)
                  .code,
              0);
    ASSERT_EQ(RunCli("scene " + Quote(dir_ / "synth" / "scene_0000") + " -o " + Quote(dir_ / "scene"), dir_).code, 0);
  }
};

TEST_F(StackCommand, TheVlmPolicysHeightsPlanLikeTheSameHeightsGivenDirectly) {
  FakeOpenAiServer server({{200, CompletionBody("Three objects on a table.")},
                           {200, CompletionBody("**Reasoning:** a light rigid box on a wide box.\n**Grip:** firm\n"
                                                "**Grasp height:** 30%\n**Drop height:** 25 mm")}});
  const auto vlm = RunCli("stack " + Quote(dir_ / "scene") + " --pick 1 --onto 2 --no-video --policy vlm -o " +
                              Quote(dir_ / "vlm") + " --vlm-base-url " + server.BaseUrl() + " --vlm-model m",
                          dir_);
  ASSERT_EQ(vlm.code, 0) << vlm.err;
  EXPECT_THAT(vlm.out, HasSubstr("firm grip at 30 % of the height and a 2.5 cm drop"));
  ASSERT_EQ(server.received().size(), 2u);
  const std::string asked = server.received()[1].body["messages"].back().dump();
  EXPECT_THAT(asked, HasSubstr("pick up object 1"));
  EXPECT_THAT(asked, HasSubstr("on top of object 2"));
  const nlohmann::json v = ReadJsonFile(dir_ / "vlm" / "stack.json");
  EXPECT_EQ(v["policy"], "vlm");
  EXPECT_EQ(v["grasp_reasoning"]["grip"], "firm");
  EXPECT_NEAR(v["grasp_reasoning"]["drop_height_m"].get<double>(), 0.025, 1e-12);
  EXPECT_THAT(v["grasp_reasoning"]["reasoning"].get<std::string>(), HasSubstr("light rigid box"));

  const auto direct =
      RunCli("stack " + Quote(dir_ / "scene") +
                 " --pick 1 --onto 2 --no-video --grasp-fraction 0.3 --drop-height-cm 2.5 -o " + Quote(dir_ / "direct"),
             dir_);
  ASSERT_EQ(direct.code, 0) << direct.err;
  const nlohmann::json d = ReadJsonFile(dir_ / "direct" / "stack.json");
  EXPECT_EQ(d["policy"], "direct-3d");
  EXPECT_EQ(v["end_effector_waypoints_m"], d["end_effector_waypoints_m"]);
  EXPECT_EQ(v["placed"], d["placed"]);
}

TEST_F(StackCommand, TheVlmPolicyRefusesHandGivenHeightsAndReportsABadReply) {
  const auto both = RunCli("stack " + Quote(dir_ / "scene") + " --pick 1 --onto 2 --policy vlm --drop-height-cm 2 -o " +
                               Quote(dir_ / "both") + " --vlm-base-url http://127.0.0.1:9 --vlm-model m",
                           dir_);
  EXPECT_EQ(both.code, 1);
  EXPECT_THAT(both.err, HasSubstr("leave out --grasp-fraction and --drop-height-cm"));
  FakeOpenAiServer server(
      {{200, CompletionBody("Three objects on a table.")}, {200, CompletionBody("Grip: normal\nDrop height: 1 cm")}});
  const auto bad = RunCli("stack " + Quote(dir_ / "scene") + " --pick 1 --onto 2 --policy vlm -o " +
                              Quote(dir_ / "bad") + " --vlm-base-url " + server.BaseUrl() + " --vlm-model m",
                          dir_);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("VLM stage 'grasp': the reply gives no grasp height"));
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "stack.json"));
}

}  // namespace
}  // namespace spatialpin

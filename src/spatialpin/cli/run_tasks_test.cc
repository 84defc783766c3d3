// `spatialpin run --tasks` against a real OpenAI-compatible server on
// loopback: the tasks stage proposes and plans, an object whose proposal
// fails keeps its reason, and the report shows both.

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/report/html_check_test.h"
#include "spatialpin/util/file_bytes.h"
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
using spatialpin::testing::ScriptedReply;
using spatialpin::testing::TwoObjectSceneReplies;
using ::testing::HasSubstr;

class RunTasks : public spatialpin::testing::TempDirTest {};

TEST_F(RunTasks, TheTasksStagePlansWhatItCanAndTheReportShowsEveryOutcome) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 4 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code, 0);
  std::vector<ScriptedReply> script = TwoObjectSceneReplies();
  script.insert(script.end(), {
      // The tasks stage resumes the scene stage's conversation: object 0's tasks and plan, then object 1's.
      {200, CompletionBody("Task name: Spin in place\nManipulating object: 0\nInteracting object: 0\n"
                           "Description: Turn object 0 a quarter turn.")},
      {200, CompletionBody("1. rotate_self: Rotate Manipulating Object [0] around its local axis [z] by [90] degrees.")},
      {200, CompletionBody("Nothing useful can be done here.")},
  });
  FakeOpenAiServer server(script);
  const auto r = RunCli("run " + Quote(dir_ / "synth" / "scene_0000") + " --tasks --no-video -o " + Quote(dir_ / "out") +
                            " --plain-progress --vlm-base-url " + server.BaseUrl() + " --vlm-model m --vlm-reprompts 0",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(server.received().size(), 6u);
  EXPECT_THAT(r.err, HasSubstr("tasks: task 00_spin-in-place (Spin in place): planned"));
  const nlohmann::json tasks = ReadJsonFile(dir_ / "out" / "05_tasks" / "tasks.json");
  EXPECT_EQ(tasks["planned"], 1);
  EXPECT_THAT(tasks["objects"][1]["error"].get<std::string>(), HasSubstr("VLM stage 'tasks'"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "05_tasks" / "tasks" / "00_spin-in-place" / "trajectory.json"));

  const std::string html = ReadFileBytes(dir_ / "out" / "report.html");
  EXPECT_EQ(spatialpin::testing::CheckWellFormedHtml(html), "");
  for (const std::string& ref : spatialpin::testing::ReferencedPaths(html)) EXPECT_TRUE(fs::exists(dir_ / "out" / ref)) << ref;
  EXPECT_THAT(html, HasSubstr("Proposed tasks"));
  EXPECT_THAT(html, HasSubstr("Spin in place"));
  EXPECT_THAT(html, HasSubstr("planned: 1 steps"));
  EXPECT_THAT(html, HasSubstr("Object 1: no tasks"));
  EXPECT_THAT(html, HasSubstr("animation.glb"));
}

}  // namespace
}  // namespace spatialpin

// `spatialpin tasks` against a real OpenAI-compatible server on loopback:
// propose tasks, plan each, keep going past a task whose plan is unusable,
// and replay the whole run offline from its cassette.

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/reason/prompt_library.h"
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
using spatialpin::testing::TwoObjectSceneReplies;
using spatialpin::testing::ScriptedReply;
using ::testing::HasSubstr;

class TasksCommand : public spatialpin::testing::TempDirTest {};

TEST(TasksPrompt, TheMotionPromptsExampleStepsParseAsTheFourManipulations) {
  const std::string prompt = FillPrompt(kStageMotion, {{"task_name", "Pour"},
                                                       {"description", "Pour the mug into the bowl."},
                                                       {"object", "0"},
                                                       {"object_name", "mug"},
                                                       {"target", "1"},
                                                       {"target_name", "bowl"}});
  // The reply format block, with the placeholder indices a model fills in.
  std::string example = prompt.substr(prompt.find("Task name:"));
  for (const auto& [ref, id] : {std::pair{"[T]", "[1]"}, {"[P]", "[1]"}, {"[Q]", "[0]"}})
    for (size_t at; (at = example.find(ref)) != std::string::npos;) example.replace(at, 3, id);
  const MotionPlan plan = ParseMotionPlanText(example, "motion prompt");
  EXPECT_EQ(plan.task_name, "Pour");
  EXPECT_EQ(plan.manipulating_object, 0);
  EXPECT_EQ(plan.interacting_object, 1);
  ASSERT_EQ(plan.steps.size(), 4u);
  EXPECT_EQ(plan.steps[0].kind, ManipulationKind::kRotateSelf);
  EXPECT_EQ(plan.steps[1].kind, ManipulationKind::kRotateWref);
  EXPECT_EQ(plan.steps[2].kind, ManipulationKind::kTranslateTarObj);
  EXPECT_EQ(plan.steps[3].kind, ManipulationKind::kTranslateDirecAxis);
}

TEST_F(TasksCommand, ProposesPlansEveryTaskAndReplaysOffline) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 4 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code,
            0);
  const fs::path frame = dir_ / "synth" / "scene_0000";
  std::vector<ScriptedReply> script = TwoObjectSceneReplies();
  script.insert(script.end(), {
      {200, CompletionBody("**Task name:** Lift over\nManipulating object: 0\nInteracting object: 1\n"
                           "Description: Hold object 0 high above object 1.\n\n"
                           "Task name: Vague idea\nManipulating object: 0\nInteracting object: 1\n"
                           "Description: Do something with it.\n\n"
                           "Task name: Spin in place\nManipulating object: 0\nInteracting object: 0\n"
                           "Description: Turn object 0 a quarter turn.")},
      {200,
       CompletionBody("1. translate_tar_obj: Move Manipulating Object [0] to [0, 0, 40] cm relative to Target "
                      "Object [1]'s local [x, y, z] axes.\n2. rotate_wref: Rotate Manipulating Object [0] relative "
                      "to Target Object [1] around [pitch] axis by [30] degrees.")},
      {200, CompletionBody("I would carefully pick it up and see what happens.")},
      {200,
       CompletionBody("1. rotate_self: Rotate Manipulating Object [0] around its local axis [z] by [90] degrees.")},
  });
  // Each reply in its turn: no re-asking (tested below) shifts them.
  const std::string common = "tasks " + Quote(frame) + " --object 0 --no-video --vlm-reprompts 0 ";
  {
    FakeOpenAiServer server(script);
    const auto r = RunCli(common + "-o " + Quote(dir_ / "live") + " --vlm-base-url " + server.BaseUrl() +
                              " --vlm-model test-model --vlm-record " + Quote(dir_ / "cassette"),
                          dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("2 of 3 tasks planned"));
    const auto received = server.received();
    ASSERT_EQ(received.size(), 7u);
    const std::string tasks_prompt = received[3].body["messages"].back().dump();
    EXPECT_THAT(tasks_prompt, HasSubstr("three tasks"));
    EXPECT_THAT(tasks_prompt, HasSubstr("Object 1:"));
    EXPECT_THAT(received[4].body["messages"].back().dump(), HasSubstr("Task: Lift over"));
    EXPECT_THAT(received[6].body["messages"].back().dump(), HasSubstr("Task: Spin in place"));
  }
  const nlohmann::json live = ReadJsonFile(dir_ / "live" / "tasks.json");
  ASSERT_EQ(live["tasks"].size(), 3u);
  EXPECT_EQ(live["planned"], 2);
  const nlohmann::json& lift = live["tasks"][0];
  EXPECT_EQ(lift["status"], "planned");
  EXPECT_EQ(lift["interacting_object"], 1);
  EXPECT_EQ(lift["steps"], 2);
  const fs::path lift_dir = dir_ / "live" / "tasks" / lift["folder"].get<std::string>();
  for (const char* f : {"motion_reply.txt", "plan.json", "trajectory.json", "animation.glb"})
    EXPECT_TRUE(fs::exists(lift_dir / f)) << f;
  // The translation's waypoint is 40 cm from object 1's centre along its z axis.
  const nlohmann::json trajectory = ReadJsonFile(lift_dir / "trajectory.json");
  const nlohmann::json scene = ReadJsonFile(dir_ / "live" / "scene" / "scene.json");
  const nlohmann::json* target = nullptr;
  for (const nlohmann::json& o : scene["objects"])
    if (o["id"] == 1) target = &o;
  ASSERT_NE(target, nullptr);
  bool checked = false;
  for (const nlohmann::json& w : trajectory["waypoints"]) {
    if (w["op"] != "translate_tar_obj") continue;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(w["planned"]["position_m"][i].get<double>(),
                  (*target)["center_m"][i].get<double>() + 0.40 * (*target)["axes"]["z"][i].get<double>(), 1e-6);
    checked = true;
  }
  EXPECT_TRUE(checked);
  EXPECT_FALSE(trajectory["poses"].empty());
  const nlohmann::json& vague = live["tasks"][1];
  EXPECT_EQ(vague["status"], "failed");
  EXPECT_THAT(vague["error"].get<std::string>(), HasSubstr("motion_reply.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "live" / "tasks" / vague["folder"].get<std::string>() / "motion_reply.txt"));
  EXPECT_EQ(live["tasks"][2]["status"], "planned");
  EXPECT_EQ(live["tasks"][2]["interacting_object"], 0);
  EXPECT_TRUE(fs::exists(dir_ / "live" / "scene" / "scene.json"));

  // Offline, from the cassette: the same tasks and plans.
  const auto replay =
      RunCli(common + "-o " + Quote(dir_ / "replay") + " --vlm-replay " + Quote(dir_ / "cassette"), dir_);
  ASSERT_EQ(replay.code, 0) << replay.err;
  const nlohmann::json again = ReadJsonFile(dir_ / "replay" / "tasks.json");
  ASSERT_EQ(again["tasks"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again["tasks"][i]["status"], live["tasks"][i]["status"]) << i;
    EXPECT_EQ(again["tasks"][i]["name"], live["tasks"][i]["name"]) << i;
  }
  EXPECT_EQ(ReadJsonFile(dir_ / "replay" / "tasks" / lift["folder"].get<std::string>() / "plan.json"),
            ReadJsonFile(lift_dir / "plan.json"));
}

TEST_F(TasksCommand, AnUnusableTasksReplyFailsNamingTheStage) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 4 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code,
            0);
  ASSERT_EQ(RunCli("scene " + Quote(dir_ / "synth" / "scene_0000") + " -o " + Quote(dir_ / "scene"), dir_).code, 0);
  FakeOpenAiServer server(
      {{200, CompletionBody("Two objects stand on a table.")}, {200, CompletionBody("What a lovely table.")}});
  const auto r = RunCli("tasks " + Quote(dir_ / "scene") + " --object 1 -o " + Quote(dir_ / "out") +
                            " --vlm-base-url " + server.BaseUrl() + " --vlm-model m --vlm-reprompts 0",
                        dir_);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("VLM stage 'tasks'"));
  EXPECT_THAT(r.out, HasSubstr("lovely table"));
  EXPECT_THAT(r.err, HasSubstr("no task could be planned"));
  const nlohmann::json summary = ReadJsonFile(dir_ / "out" / "tasks.json");
  EXPECT_THAT(summary["objects"][0]["error"].get<std::string>(), HasSubstr("VLM stage 'tasks'"));
}

TEST_F(TasksCommand, AMotionPlanThatDoesNotParseIsAskedAgainWithTheComplaint) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 4 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code,
            0);
  ASSERT_EQ(RunCli("scene " + Quote(dir_ / "synth" / "scene_0000") + " -o " + Quote(dir_ / "scene"), dir_).code, 0);
  FakeOpenAiServer server(
      {{200, CompletionBody("Two objects stand on a table.")},
       {200, CompletionBody("Task name: Spin in place\nManipulating object: 1\nInteracting object: 1\n"
                            "Description: Turn object 1 a quarter turn.")},
       {200, CompletionBody("I would carefully pick it up and see what happens.")},
       {200, CompletionBody("1. rotate_self: Rotate Manipulating Object [1] around its local axis [z] by [90] degrees.")}});
  const auto r = RunCli("tasks " + Quote(dir_ / "scene") + " --object 1 --no-video -o " + Quote(dir_ / "out") +
                            " --vlm-base-url " + server.BaseUrl() + " --vlm-model m",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("1 of 1 tasks planned"));
  const auto received = server.received();
  ASSERT_EQ(received.size(), 4u);
  const std::string again = received[3].body["messages"].back().dump();
  EXPECT_THAT(again, HasSubstr("could not be read"));
  EXPECT_THAT(again, HasSubstr("motion plan"));
}

}  // namespace
}  // namespace spatialpin

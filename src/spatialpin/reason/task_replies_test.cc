#include "spatialpin/reason/task_replies.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using spatialpin::testing::ErrorOf;

TEST(TasksReply, ReadsThePromptsFormat) {
  const TasksReply r = ParseTasksReply(
      "Task name: Can to bowl transfer\nManipulating object: 3\nInteracting object: 4\n"
      "Description: Move the can over the bowl and pour.\n\n"
      "Task name: Can rotation\nManipulating object: 3\nInteracting object: 3\nDescription: Turn the can 90 degrees.",
      3);
  ASSERT_EQ(r.tasks.size(), 2u);
  EXPECT_EQ(r.tasks[0].name, "Can to bowl transfer");
  EXPECT_EQ(r.tasks[0].manipulating, 3);
  EXPECT_EQ(r.tasks[0].interacting, 4);
  EXPECT_EQ(r.tasks[0].description, "Move the can over the bowl and pour.");
  EXPECT_EQ(r.tasks[1].interacting, 3);
  EXPECT_TRUE(r.skipped.empty());
}

TEST(TasksReply, ToleratesMarkdownThePapersLabelsAndSelfWords) {
  const TasksReply r = ParseTasksReply(
      "Here are the tasks:\n\n### 1. **Task Name:** Stack the box\n- **Manipulating obj idx:** [2]\n"
      "- **Interacting obj idx:** Object 0 (the book)\n- **Description:** Place the box on the book.\n\n"
      "2. Task: Box spin\n* Interacting obj idx: none (itself)\n* Description: Rotate the box about z.",
      2);
  ASSERT_EQ(r.tasks.size(), 2u);
  EXPECT_EQ(r.tasks[0].name, "Stack the box");
  EXPECT_EQ(r.tasks[0].interacting, 0);
  EXPECT_EQ(r.tasks[1].name, "Box spin");
  EXPECT_EQ(r.tasks[1].manipulating, 2);  // left out: the object asked about
  EXPECT_EQ(r.tasks[1].interacting, 2);
}

TEST(TasksReply, ReadsJson) {
  const TasksReply r = ParseTasksReply(
      "```json\n{\"tasks\": [{\"task_name\": \"Pour\", \"manipulating_object\": 1, \"interacting_object\": 0, "
      "\"description\": \"Pour into the bowl\"}]}\n```",
      1);
  ASSERT_EQ(r.tasks.size(), 1u);
  EXPECT_EQ(r.tasks[0].name, "Pour");
  EXPECT_EQ(r.tasks[0].interacting, 0);
}

TEST(TasksReply, SkipsIncompleteBlocksWithAReasonAndFailsWhenNoneIsLeft) {
  const TasksReply r = ParseTasksReply(
      "Task name: Good\nInteracting object: 1\nDescription: ok\n\nTask name: Vague\nDescription: do something", 0);
  ASSERT_EQ(r.tasks.size(), 1u);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_THAT(r.skipped[0], HasSubstr("'Vague': no interacting object"));
  const std::string e = ErrorOf([] { ParseTasksReply("I think the scene is a kitchen.", 0); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'tasks'"));
  EXPECT_THAT(e, HasSubstr("kitchen"));
  EXPECT_THAT(ErrorOf([] { ParseTasksReply("Task name: X\nDescription: y", 0); }), HasSubstr("no interacting object"));
}

TEST(GraspReply, ReadsGripHeightsAndUnits) {
  const GraspReply g = ParseGraspReply(
      "**Reasoning:** a plush toy is soft and light.\n**Grip:** Firm\n**Grasp height:** 40%\n**Drop height:** 30 mm");
  EXPECT_TRUE(g.firm);
  EXPECT_NEAR(g.grasp_height_fraction, 0.4, 1e-12);
  EXPECT_NEAR(g.drop_height_m, 0.03, 1e-12);
  EXPECT_THAT(g.reasoning, HasSubstr("plush"));
  const GraspReply h = ParseGraspReply("Grip: normal\nGrasp height: 0.5 of its height\nDrop height: 1.5");
  EXPECT_FALSE(h.firm);
  EXPECT_NEAR(h.drop_height_m, 0.015, 1e-12);  // a bare number is centimetres, as the prompt asks
}

TEST(GraspReply, MissingOrOutOfRangeValuesAreErrors) {
  EXPECT_THAT(ErrorOf([] { ParseGraspReply("Grip: firm\nDrop height: 1 cm"); }), HasSubstr("no grasp height"));
  EXPECT_THAT(ErrorOf([] { ParseGraspReply("Grasp height: 0.5"); }), HasSubstr("no drop height"));
  EXPECT_THAT(ErrorOf([] { ParseGraspReply("Grasp height: 1.7\nDrop height: 1 cm"); }), HasSubstr("outside 0.05-0.95"));
  EXPECT_THAT(ErrorOf([] { ParseGraspReply("Grasp height: 0.5\nDrop height: 50 cm"); }), HasSubstr("outside 0-20 cm"));
}

}  // namespace
}  // namespace spatialpin

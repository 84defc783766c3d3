#pragma once

// Parsers for the replies of the robot-task stages: task proposal (paper,
// appendix "Task Proposal") and the grasp/drop reasoning of pick and stack.
// The motion plan's reply is parsed by plan/motion_plan.h. Errors follow
// reply_parsers.h: spatialpin::Error "VLM stage '<stage>': ...; reply: ...".

#include <string>
#include <string_view>
#include <vector>

namespace spatialpin {

// One proposed task. The interacting object equals the manipulating one for
// a task with that object alone (a rotation).
struct ProposedTask {
  std::string name;
  int manipulating = -1;
  int interacting = -1;
  std::string description;
};

struct TasksReply {
  std::vector<ProposedTask> tasks;
  // Blocks that were left out, each with why ("task 'X': no interacting object").
  std::vector<std::string> skipped;
};

// Blocks of "Task name:" (or "Task:", "Task category:", "Name:"),
// "Manipulating obj idx:", "Interacting obj idx:", "Description:" lines, in
// any markdown, or a JSON array of {"name"|"task_name", "manipulating_object",
// "interacting_object", "description"} (optionally under "tasks"). A missing
// manipulating object is `manipulating`; an interacting object written as
// "none", "itself", "self" or "the same" is the manipulating one. A block
// without a name or without an interacting object is skipped with a reason.
// Throws when no task is left.
TasksReply ParseTasksReply(std::string_view reply, int manipulating);

// How the gripper holds the picked object and where it lets go.
struct GraspReply {
  std::string reasoning;
  bool firm = false;                  // "Grip: firm"
  double grasp_height_fraction = 0.5;  // above the object's bottom, × its height
  double drop_height_m = 0.01;         // above the target's top
};

// "Grip: firm|normal", "Grasp height: 0.4" (or "40 %"), "Drop height: 2 cm"
// (other length units are read; a bare number is centimetres, as asked).
// Throws when the grasp or drop height is missing or out of range (grasp
// 0.05–0.95, drop 0–20 cm).
GraspReply ParseGraspReply(std::string_view reply);

}  // namespace spatialpin

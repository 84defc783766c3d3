#include "spatialpin/reason/task_replies.h"

#include <optional>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/reason/reply_parsers.h"
#include "spatialpin/reason/reply_text.h"
#include "spatialpin/util/bounded_text.h"

namespace spatialpin {

namespace {

using reply::CleanLines;
using reply::Fail;
using reply::kIcase;
using reply::Labelled;
using reply::LastLabelled;
using reply::Trim;

constexpr std::string_view kTasksStage = "tasks";
constexpr std::string_view kGraspStage = "grasp";

// The object index in "5", "[5]", "Object 5 (mug)", or the manipulating one
// for "none"/"itself"; nullopt when the text names neither.
std::optional<int> ObjectIndex(const std::string& text, int manipulating) {
  static const std::regex kDigits(R"(-?\d+)");
  static const std::regex kSelf(R"(\b(none|itself|self|same|n/?a)\b)", kIcase);
  std::smatch m;
  if (std::regex_search(text, m, kDigits)) return ToInt(m.str(), "object index");
  if (std::regex_search(text, kSelf)) return manipulating;
  return std::nullopt;
}

struct PendingTask {
  ProposedTask task;
  bool has_interacting = false;
};

void Finish(std::optional<PendingTask>& pending, TasksReply& out) {
  if (!pending) return;
  ProposedTask& t = pending->task;
  if (t.name.empty()) {
    out.skipped.push_back(fmt::format("a task without a name ('{}')", t.description));
  } else if (!pending->has_interacting) {
    out.skipped.push_back(fmt::format("task '{}': no interacting object", t.name));
  } else {
    if (t.description.empty()) t.description = t.name;
    out.tasks.push_back(std::move(t));
  }
  pending.reset();
}

std::optional<TasksReply> ParseTasksJson(std::string_view reply, int manipulating) {
  const std::size_t b = reply.find_first_of("[{"), e = reply.find_last_of("]}");
  if (b == std::string_view::npos || e == std::string_view::npos || e < b) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(reply.substr(b, e - b + 1), nullptr, false);
  if (j.is_object() && j.contains("tasks")) j = j["tasks"];
  if (!j.is_array()) return std::nullopt;
  TasksReply out;
  for (const nlohmann::json& item : j) {
    if (!item.is_object()) continue;
    auto text = [&](std::initializer_list<const char*> keys) -> std::string {
      for (const char* k : keys)
        if (item.contains(k)) return item[k].is_string() ? item[k].get<std::string>() : item[k].dump();
      return "";
    };
    std::optional<PendingTask> p{PendingTask{}};
    p->task.name = Trim(text({"name", "task_name", "task"}));
    p->task.description = Trim(text({"description"}));
    p->task.manipulating = ObjectIndex(text({"manipulating_object", "manipulating"}), manipulating).value_or(manipulating);
    if (auto i = ObjectIndex(text({"interacting_object", "interacting"}), p->task.manipulating)) {
      p->task.interacting = *i;
      p->has_interacting = true;
    }
    Finish(p, out);
  }
  return out;
}

}  // namespace

TasksReply ParseTasksReply(std::string_view reply, int manipulating) {
  if (auto json = ParseTasksJson(reply, manipulating); json && !json->tasks.empty()) return *json;
  reply::CheckBounds(kTasksStage, reply);
  static const std::regex kLabels(
      R"(^(?:\d+\s*[.)]\s*)?(task\s*name|task\s*category|task|name|manipulating\s*obj\w*(?:\s*(?:idx|index|id))?|interacting\s*obj\w*(?:\s*(?:idx|index|id))?|description)\s*[:=]\s*(.*)$)",
      kIcase);
  TasksReply out;
  std::optional<PendingTask> pending;
  for (const std::string& line : CleanLines(reply)) {
    const auto l = Labelled(line, kLabels);
    if (!l) continue;
    const auto& [label, value] = *l;
    const bool starts_task = label.rfind("task", 0) == 0 || label == "name";
    if (starts_task) {
      Finish(pending, out);
      pending = PendingTask{};
      pending->task.name = Trim(value, " \t\"'.");
      pending->task.manipulating = manipulating;
      continue;
    }
    if (!pending) {
      pending = PendingTask{};
      pending->task.manipulating = manipulating;
    }
    if (label.rfind("manipulating", 0) == 0) {
      pending->task.manipulating = ObjectIndex(value, manipulating).value_or(manipulating);
    } else if (label.rfind("interacting", 0) == 0) {
      if (auto i = ObjectIndex(value, pending->task.manipulating)) {
        pending->task.interacting = *i;
        pending->has_interacting = true;
      }
    } else {
      pending->task.description = value;
    }
  }
  Finish(pending, out);
  if (out.tasks.empty())
    Fail(kTasksStage,
         out.skipped.empty() ? "the reply holds no task (expected 'Task name:' blocks)"
                             : "no complete task: " + out.skipped.front(),
         reply);
  return out;
}

GraspReply ParseGraspReply(std::string_view reply) {
  static const std::regex kLabels(R"(^(reasoning|grip|grasp\s*height|grasp|drop\s*height|drop|release\s*height)\s*[:=]\s*(.*)$)",
                                  kIcase);
  reply::CheckBounds(kGraspStage, reply);
  const std::vector<std::string> lines = CleanLines(reply);
  GraspReply out;
  out.reasoning = LastLabelled(lines, kLabels, std::regex("^reasoning")).value_or("");
  if (const auto grip = LastLabelled(lines, kLabels, std::regex("^grip")))
    out.firm = std::regex_search(*grip, std::regex(R"(\bfirm)", kIcase));

  static const std::regex kNumber(R"((\d+(?:\.\d+)?|\.\d+)\s*(%)?)");
  std::smatch m;
  const auto grasp = LastLabelled(lines, kLabels, std::regex("^grasp"));
  if (!grasp || !std::regex_search(*grasp, m, kNumber)) Fail(kGraspStage, "the reply gives no grasp height", reply);
  out.grasp_height_fraction = ToDouble(m.str(1), "grasp height") / (m[2].matched ? 100.0 : 1.0);
  if (out.grasp_height_fraction < 0.05 || out.grasp_height_fraction > 0.95)
    Fail(kGraspStage, fmt::format("grasp height {} is outside 0.05-0.95 of the object's height", out.grasp_height_fraction),
         reply);

  const auto drop = LastLabelled(lines, kLabels, std::regex("^(drop|release)"));
  if (!drop) Fail(kGraspStage, "the reply gives no drop height", reply);
  if (const std::vector<double> lengths = FindLengthsM(*drop); !lengths.empty()) {
    out.drop_height_m = lengths.front();
  } else if (std::regex_search(*drop, m, kNumber)) {
    out.drop_height_m = ToDouble(m.str(1), "drop height") / 100;
  } else {
    Fail(kGraspStage, "the drop height has no number", reply);
  }
  if (out.drop_height_m < 0 || out.drop_height_m > 0.20)
    Fail(kGraspStage, fmt::format("drop height {:.1f} cm is outside 0-20 cm", 100 * out.drop_height_m), reply);
  return out;
}

}  // namespace spatialpin

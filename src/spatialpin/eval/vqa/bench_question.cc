#include "spatialpin/eval/vqa/bench_question.h"

#include <algorithm>
#include <fstream>
#include <functional>

#include <fmt/format.h>

#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::vqa {
namespace fs = std::filesystem;
namespace {

GroundTruth ReadTruth(const JsonAt& a) {
  GroundTruth t;
  const std::string type = a["type"].String();
  const JsonAt value = a["value"];
  if (type == "yes_no") {
    t.type = GroundTruth::Type::kYesNo;
    t.yes = value.Bool();
  } else if (type == "number") {
    t.type = GroundTruth::Type::kNumber;
    t.unit = a["unit"].String();
    if (auto si = UnitToSi(t.unit, Dimension::kLength)) {
      t.dimension = Dimension::kLength;
      t.value_si = value.Number() * *si;
    } else if (auto rad = UnitToSi(t.unit, Dimension::kAngle)) {
      t.dimension = Dimension::kAngle;
      t.value_si = value.Number() * *rad;
    } else {
      a["unit"].Fail(fmt::format("is '{}', not a length or angle unit (m, cm, mm, in, ft, deg, rad)", t.unit));
    }
  } else if (type == "object") {
    t.type = GroundTruth::Type::kObject;
    t.object = value.Int();
  } else if (type == "objects") {
    t.type = GroundTruth::Type::kObjects;
    for (size_t i = 0; i < value.ArraySize(); ++i) t.objects.push_back(value[i].Int());
  } else if (type == "count") {
    t.type = GroundTruth::Type::kCount;
    t.count = value.Int();
  } else if (type == "direction") {
    t.type = GroundTruth::Type::kDirection;
    t.direction = value.String();
  } else {
    a["type"].Fail(fmt::format("is '{}', not one of yes_no, number, object, objects, count, direction", type));
  }
  return t;
}

// A frame path as written, resolved against the file's folder, else its
// parent (a synth scene's questions.jsonl names "scene_0003" from one level up).
fs::path ResolveFrame(const fs::path& file, const std::string& frame) {
  const fs::path p(frame);
  if (p.is_absolute()) return p;
  const fs::path here = file.parent_path() / p;
  if (fs::exists(here)) return here;
  const fs::path up = file.parent_path().parent_path() / p;
  return fs::exists(up) ? up : here;
}

// Calls `fn(record, "file:line")` for every non-blank line.
void ForEachJsonLine(const fs::path& file, const std::function<void(const nlohmann::json&, const std::string&)>& fn) {
  std::ifstream in(file);
  if (!in) throw Error(fmt::format("{}: cannot open the file", file.string()));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = fmt::format("{}:{}", file.string(), number);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number beyond double
      throw Error(fmt::format("{}: not JSON ({})", where, e.what()));
    }
    fn(j, where);
  }
}

void ReadFile(const fs::path& file, std::vector<BenchQuestion>& out) {
  ForEachJsonLine(file, [&](const nlohmann::json& j, const std::string& where) {
    const JsonAt at(j, where);
    BenchQuestion q;
    q.id = at["id"].String();
    const JsonAt frames = at["frames"];
    if (frames.ArraySize() < 1 || frames.ArraySize() > 2)
      throw Error(fmt::format("{}: 'frames' must list one or two frame folders", where));
    for (size_t i = 0; i < frames.ArraySize(); ++i) q.frames.push_back(ResolveFrame(file, frames[i].String()));
    q.category = at["category"].String();
    q.kind = at["kind"].String();
    if (q.kind != "qualitative" && q.kind != "quantitative")
      throw Error(fmt::format("{}: 'kind' must be qualitative or quantitative, not '{}'", where, q.kind));
    q.family = at["template"].String();
    q.question = at["question"].String();
    if (auto objects = at.Find("objects"))
      for (size_t i = 0; i < objects->ArraySize(); ++i) q.objects.push_back((*objects)[i].Int());
    q.truth = ReadTruth(at["answer"]);
    if (q.Quantitative() != (q.truth.type == GroundTruth::Type::kNumber))
      throw Error(fmt::format("{}: a {} question needs {} answer", where, q.kind,
                              q.Quantitative() ? "a number" : "a non-number"));
    out.push_back(std::move(q));
  });
}

}  // namespace

std::vector<nlohmann::json> ReadJsonLines(const fs::path& path) {
  std::vector<nlohmann::json> out;
  ForEachJsonLine(path, [&](const nlohmann::json& j, const std::string&) { out.push_back(j); });
  return out;
}

std::vector<BenchQuestion> ReadBenchmark(const fs::path& path) {
  std::vector<BenchQuestion> questions;
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path))
      if (fs::is_regular_file(entry.path() / "questions.jsonl")) files.push_back(entry.path() / "questions.jsonl");
    if (files.empty())
      throw Error(fmt::format("{}: no */questions.jsonl in this folder (give a benchmark .jsonl file or a synth dataset)",
                              path.string()));
    std::sort(files.begin(), files.end());
    for (const auto& f : files) ReadFile(f, questions);
  } else {
    if (!fs::exists(path)) throw Error(fmt::format("{}: no such benchmark file", path.string()));
    ReadFile(path, questions);
  }
  return questions;
}

nlohmann::json ToJson(const BenchQuestion& q, const std::vector<std::string>& frames_relative) {
  nlohmann::json answer;
  const GroundTruth& t = q.truth;
  switch (t.type) {
    case GroundTruth::Type::kYesNo: answer = {{"type", "yes_no"}, {"value", t.yes}}; break;
    case GroundTruth::Type::kNumber:
      answer = {{"type", "number"}, {"value", t.value_si / UnitToSi(t.unit, t.dimension).value()}, {"unit", t.unit}};
      break;
    case GroundTruth::Type::kObject: answer = {{"type", "object"}, {"value", t.object}}; break;
    case GroundTruth::Type::kObjects: answer = {{"type", "objects"}, {"value", t.objects}}; break;
    case GroundTruth::Type::kCount: answer = {{"type", "count"}, {"value", t.count}}; break;
    case GroundTruth::Type::kDirection: answer = {{"type", "direction"}, {"value", t.direction}}; break;
  }
  return {{"id", q.id},           {"frames", frames_relative}, {"category", q.category}, {"kind", q.kind},
          {"template", q.family}, {"question", q.question},    {"objects", q.objects},   {"answer", answer}};
}

}  // namespace spatialpin::vqa

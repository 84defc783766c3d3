#include "spatialpin/plan/motion_plan.h"

#include <algorithm>
#include <cctype>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/bounded_text.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

constexpr const char* kPlanSchema = "spatialpin-motion-plan/1";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// Lower case, markdown marks and list numbering removed, Unicode minus and
// degree sign spelled in ASCII.
std::string Normalize(std::string line) {
  line = Replace(line, "\xE2\x88\x92", "-");  // U+2212 minus
  line = Replace(line, "\xE2\x80\x93", "-");  // en dash
  line = Replace(line, "\xC2\xB0", " deg");  // degree sign
  std::string out;
  for (char c : line)
    if (c != '*' && c != '`' && c != '#') out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  static const std::regex numbering(R"(^\s*(?:(?:step|waypoint)\s*)?(?:\d+\s*[.):]|[-+•>])\s*)");
  return std::regex_replace(out, numbering, "", std::regex_constants::format_first_only);
}

std::optional<ManipulationKind> KeywordKind(const std::string& s, size_t& end) {
  static const std::regex keyword(R"(\b(rotate[ _-]?self|rotate[ _-]?wref|translate[ _-]?tar[ _-]?obj|translate[ _-]?direc[ _-]?axis)\b)");
  std::smatch m;
  if (!std::regex_search(s, m, keyword)) return std::nullopt;
  end = static_cast<size_t>(m.position(0) + m.length(0));
  const std::string k = m.str(1);
  if (k.rfind("rotate", 0) == 0) return k.find("self") != std::string::npos ? ManipulationKind::kRotateSelf
                                                                             : ManipulationKind::kRotateWref;
  return k.find("tar") != std::string::npos ? ManipulationKind::kTranslateTarObj : ManipulationKind::kTranslateDirecAxis;
}

// A manipulation written without its keyword, recognised from the paper's wording.
std::optional<ManipulationKind> WordingKind(const std::string& s) {
  const auto has = [&](const char* w) { return s.find(w) != std::string::npos; };
  if (!has("obj")) return std::nullopt;
  if (std::regex_search(s, std::regex(R"(^\s*rotate\b)"))) {
    if (has("relative to") || has("pitch") || has("yaw") || has("roll")) return ManipulationKind::kRotateWref;
    return ManipulationKind::kRotateSelf;
  }
  if (std::regex_search(s, std::regex(R"(^\s*(move|translate)\b)"))) {
    if (has("along") || has("vector") || has("toward") || has("away")) return ManipulationKind::kTranslateDirecAxis;
    if (has("relative to") || has("local")) return ManipulationKind::kTranslateTarObj;
  }
  return std::nullopt;
}

int IdCount(ManipulationKind kind) {
  switch (kind) {
    case ManipulationKind::kRotateSelf: return 1;
    case ManipulationKind::kRotateWref:
    case ManipulationKind::kTranslateTarObj: return 2;
    case ManipulationKind::kTranslateDirecAxis: return 3;
  }
  return 1;
}

// The object ids a line names, in order, and the line with them blanked out.
std::vector<int> TakeObjectIds(std::string& s) {
  static const std::regex id(R"(\bobj(?:ect)?s?(?:[\s_]*(?:idx|index|id|#|no\.?))?[\s_]*[\[(]?\s*(\d+)\s*[\])]?)");
  std::vector<int> ids;
  std::string rest;
  auto begin = s.cbegin();
  for (std::smatch m; std::regex_search(begin, s.cend(), m, id); begin = m.suffix().first) {
    ids.push_back(ToInt(m.str(1), "object id"));
    rest.append(m.prefix().first, m.prefix().second);
    rest += " ";
  }
  rest.append(begin, s.cend());
  s = rest;
  return ids;
}

// The call form "keyword(3, 4, pitch, 75)": leading integer arguments are
// the ids; the others are returned as text for the value readers below.
bool TakeCallArguments(std::string& s, ManipulationKind kind, std::vector<int>& ids) {
  static const std::regex call(R"(^\s*\((.*)\))");
  std::smatch m;
  if (!std::regex_search(s, m, call)) return false;
  const std::string args = m.str(1);
  std::vector<std::string> parts;
  int depth = 0;
  std::string current;
  for (char c : args) {
    if (c == '[' || c == '(') ++depth;
    if (c == ']' || c == ')') --depth;
    if (c == ',' && depth == 0) {
      parts.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  parts.push_back(current);
  std::string rest;
  size_t i = 0;
  static const std::regex integer(R"(^\D*?(\d+)\D*$)");
  for (; i < parts.size() && static_cast<int>(ids.size()) < IdCount(kind); ++i) {
    std::smatch n;
    if (!std::regex_match(parts[i], n, integer)) break;
    ids.push_back(ToInt(n.str(1), "object id"));
  }
  for (; i < parts.size(); ++i) rest += parts[i] + " , ";
  s = rest;
  return true;
}

std::vector<double> Numbers(const std::string& s) {
  static const std::regex number(R"([-+]?(?:\d+\.?\d*|\.\d+))");
  std::vector<double> out;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), number); it != std::sregex_iterator(); ++it)
    out.push_back(ToDouble(it->str(), "number"));
  return out;
}

std::optional<Eigen::Vector3d> Triple(const std::string& s) {
  static const std::regex triple(
      R"([\[(]\s*([-+]?[\d.]+)\s*(?:cm)?\s*,\s*([-+]?[\d.]+)\s*(?:cm)?\s*,\s*([-+]?[\d.]+)\s*(?:cm)?\s*[\])])");
  std::smatch m;
  if (std::regex_search(s, m, triple)) return Eigen::Vector3d(ToDouble(m.str(1), "vector"), ToDouble(m.str(2), "vector"), ToDouble(m.str(3), "vector"));
  const std::vector<double> n = Numbers(s);  // the call form may list them bare
  if (n.size() >= 3) return Eigen::Vector3d(n[0], n[1], n[2]);
  return std::nullopt;
}

// Parses one manipulation line; `s` is normalised and starts after the keyword.
PlanStep ParseStep(ManipulationKind kind, std::string s, const std::string& where) {
  PlanStep step;
  step.kind = kind;
  std::vector<int> ids;
  if (!TakeCallArguments(s, kind, ids)) ids = TakeObjectIds(s);
  const auto fail = [&](const std::string& problem) -> Error {
    return Error(fmt::format("{}: {}: {}", where, ToString(kind), problem));
  };
  if (ids.empty()) throw fail("no object index (expected e.g. \"Obj [3]\")");
  step.object = ids.front();
  switch (kind) {
    case ManipulationKind::kRotateSelf: {
      std::smatch m;
      if (!std::regex_search(s, m, std::regex(R"((?:^|[^a-z])([xyz])(?:[^a-z]|$))")))
        throw fail("no axis (expected x, y or z)");
      step.self_axis = m.str(1)[0] - 'x';
      const std::vector<double> n = Numbers(s);
      if (n.empty()) throw fail("no angle in degrees");
      step.angle_deg = n.front();
      break;
    }
    case ManipulationKind::kRotateWref: {
      if (ids.size() < 2) throw fail("no target object index");
      step.target = ids[1];
      std::smatch m;
      if (!std::regex_search(s, m, std::regex(R"(\b(pitch|yaw|roll)\b)"))) throw fail("no axis (expected pitch, yaw or roll)");
      step.relative_axis = m.str(1) == "pitch" ? RelativeAxis::kPitch
                           : m.str(1) == "yaw" ? RelativeAxis::kYaw
                                               : RelativeAxis::kRoll;
      if (std::regex_search(s, m, std::regex(R"(fixed[ _-]*(towards?|back))")))
        step.fixed = m.str(1) == "back" ? FixedRotation::kBack : FixedRotation::kTowards;
      else if (const std::vector<double> n = Numbers(s); !n.empty())
        step.angle_deg = n.front();
      else
        throw fail("no angle in degrees (or fixed_towards / fixed_back)");
      break;
    }
    case ManipulationKind::kTranslateTarObj: {
      if (ids.size() < 2) throw fail("no target object index");
      step.target = ids[1];
      const auto t = Triple(s);
      if (!t) throw fail("no offset [a, b, c] in cm");
      step.offset_cm = *t;
      break;
    }
    case ManipulationKind::kTranslateDirecAxis: {
      // "Obj [3] ... from Obj [3] to Obj [4]": the last two ids are the
      // references; with only two, the manipulating object is reference 1.
      if (ids.size() < 2) throw fail("needs two reference objects (from Obj [a] to Obj [b])");
      step.ref1 = ids.size() == 2 ? ids[0] : ids[ids.size() - 2];
      step.ref2 = ids.back();
      const std::vector<double> n = Numbers(s);
      if (n.empty()) throw fail("no distance in cm");
      step.distance_cm = n.front();
      // "10 cm away from" without a sign means moving apart.
      if (s.find("away") != std::string::npos && step.distance_cm > 0 && s.find('+') == std::string::npos)
        step.distance_cm = -step.distance_cm;
      break;
    }
  }
  return step;
}

// "Manipulating obj idx: 3" and the like; nullopt when the line is not that header.
std::optional<int> HeaderId(const std::string& s, const char* word) {
  const std::regex header(std::string(R"(^\s*)") + word + R"(\w*\s+obj\w*(?:\s*(?:idx|index|id))?\s*[:=]\s*\[?\s*(-?\d+|none|n/?a|-))");
  std::smatch m;
  if (!std::regex_search(s, m, header)) return std::nullopt;
  const std::string v = m.str(1);
  return std::isdigit(static_cast<unsigned char>(v.back())) ? ToInt(v, "object id") : -1;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\"'*");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\"'*") - b + 1);
}

const char* const kSelfAxes[] = {"x", "y", "z"};

}  // namespace

std::string ToString(ManipulationKind kind) {
  switch (kind) {
    case ManipulationKind::kRotateSelf: return "rotate_self";
    case ManipulationKind::kRotateWref: return "rotate_wref";
    case ManipulationKind::kTranslateTarObj: return "translate_tar_obj";
    case ManipulationKind::kTranslateDirecAxis: return "translate_direc_axis";
  }
  return "?";
}

std::string ToString(RelativeAxis axis) {
  switch (axis) {
    case RelativeAxis::kPitch: return "pitch";
    case RelativeAxis::kYaw: return "yaw";
    case RelativeAxis::kRoll: return "roll";
  }
  return "?";
}

MotionPlan ParseMotionPlanText(const std::string& text, const std::string& what) {
  MotionPlan plan;
  if (const auto problem = TextBoundsProblem(text, kMaxPlanBytes)) throw Error(fmt::format("{}: the plan {}", what, *problem));
  std::istringstream in(text);
  int line_no = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_no;
    const std::string where = fmt::format("{} line {}", what, line_no);
    try {
      const std::string s = Normalize(raw);
      static const std::regex task_name(R"(^\s*task\s*name\s*[:=]\s*)");
      std::smatch m;
      if (std::regex_search(s, m, task_name)) {
        const std::string cleaned = Replace(Replace(raw, "*", ""), "`", "");
        const auto colon = cleaned.find_first_of(":=");
        plan.task_name = colon == std::string::npos ? "" : Trim(cleaned.substr(colon + 1));
        continue;
      }
      if (auto id = HeaderId(s, "manipulat")) {
        plan.manipulating_object = *id;
        continue;
      }
      if (auto id = HeaderId(s, "interact")) {
        plan.interacting_object = *id;
        continue;
      }
      size_t end = 0;
      std::optional<ManipulationKind> kind = KeywordKind(s, end);
      std::string rest;
      if (kind) {
        rest = s.substr(end);
        // "rotate_self: Rotate ..." : skip the separator.
        rest = std::regex_replace(rest, std::regex(R"(^\s*[:\-]+)"), "", std::regex_constants::format_first_only);
      } else if ((kind = WordingKind(s))) {
        // Without a keyword, a line is a step only when it names an object by number.
        std::string probe = s;
        if (TakeObjectIds(probe).empty()) continue;
        rest = s;
      } else {
        continue;  // prose
      }
      PlanStep step = ParseStep(*kind, rest, where);
      step.line = line_no;
      step.index = static_cast<int>(plan.steps.size());
      plan.steps.push_back(step);
    } catch (const Error& e) {
      if (std::string_view(e.what()).starts_with(where)) throw;
      throw Error(fmt::format("{}: {}", where, e.what()));  // a number out of range, found below ParseStep
    }
  }
  return plan;
}

nlohmann::json MotionPlanToJson(const MotionPlan& plan) {
  nlohmann::json steps = nlohmann::json::array();
  for (const PlanStep& s : plan.steps) {
    nlohmann::json j = {{"op", ToString(s.kind)}, {"object", s.object}};
    switch (s.kind) {
      case ManipulationKind::kRotateSelf:
        j["axis"] = kSelfAxes[s.self_axis];
        j["angle_deg"] = s.angle_deg;
        break;
      case ManipulationKind::kRotateWref:
        j["target"] = s.target;
        j["axis"] = ToString(s.relative_axis);
        if (s.fixed == FixedRotation::kNone) j["angle_deg"] = s.angle_deg;
        else j["fixed"] = s.fixed == FixedRotation::kTowards ? "towards" : "back";
        break;
      case ManipulationKind::kTranslateTarObj:
        j["target"] = s.target;
        j["offset_cm"] = {s.offset_cm.x(), s.offset_cm.y(), s.offset_cm.z()};
        break;
      case ManipulationKind::kTranslateDirecAxis:
        j["ref1"] = s.ref1;
        j["ref2"] = s.ref2;
        j["distance_cm"] = s.distance_cm;
        break;
    }
    steps.push_back(j);
  }
  return {{"schema", kPlanSchema},
          {"task_name", plan.task_name},
          {"manipulating_object", plan.manipulating_object},
          {"interacting_object", plan.interacting_object},
          {"steps", steps}};
}

MotionPlan MotionPlanFromJson(const nlohmann::json& j, const std::string& what) {
  const JsonAt root(j, what);
  if (auto schema = root.Find("schema"); schema && schema->String() != kPlanSchema)
    schema->Fail(fmt::format("must be \"{}\"", kPlanSchema));
  MotionPlan plan;
  if (auto v = root.Find("task_name")) plan.task_name = v->String();
  if (auto v = root.Find("manipulating_object")) plan.manipulating_object = v->Int();
  if (auto v = root.Find("interacting_object")) plan.interacting_object = v->Int();
  const JsonAt steps = root["steps"];
  for (size_t i = 0; i < steps.ArraySize(); ++i) {
    const JsonAt at = steps[i];
    PlanStep s;
    s.index = static_cast<int>(i);
    const std::string op = at["op"].String();
    s.object = at["object"].Int();
    const auto axis_index = [&](const std::vector<std::string>& names) {
      const std::string a = at["axis"].String();
      const auto it = std::find(names.begin(), names.end(), a);
      if (it == names.end()) at["axis"].Fail(fmt::format("must be one of {}", fmt::join(names, ", ")));
      return static_cast<int>(it - names.begin());
    };
    if (op == "rotate_self") {
      s.kind = ManipulationKind::kRotateSelf;
      s.self_axis = axis_index({"x", "y", "z"});
      s.angle_deg = at["angle_deg"].Number();
    } else if (op == "rotate_wref") {
      s.kind = ManipulationKind::kRotateWref;
      s.target = at["target"].Int();
      s.relative_axis = static_cast<RelativeAxis>(axis_index({"pitch", "yaw", "roll"}));
      if (auto fixed = at.Find("fixed")) {
        const std::string f = fixed->String();
        if (f != "towards" && f != "back") fixed->Fail("must be \"towards\" or \"back\"");
        s.fixed = f == "towards" ? FixedRotation::kTowards : FixedRotation::kBack;
      } else {
        s.angle_deg = at["angle_deg"].Number();
      }
    } else if (op == "translate_tar_obj") {
      s.kind = ManipulationKind::kTranslateTarObj;
      s.target = at["target"].Int();
      s.offset_cm = at["offset_cm"].Vec3();
    } else if (op == "translate_direc_axis") {
      s.kind = ManipulationKind::kTranslateDirecAxis;
      s.ref1 = at["ref1"].Int();
      s.ref2 = at["ref2"].Int();
      s.distance_cm = at["distance_cm"].Number();
    } else {
      at["op"].Fail("must be rotate_self, rotate_wref, translate_tar_obj or translate_direc_axis");
    }
    plan.steps.push_back(s);
  }
  return plan;
}

MotionPlan ReadMotionPlan(const std::filesystem::path& path) {
  if (path.extension() == ".json") return MotionPlanFromJson(ReadJsonFile(path), path.string());
  return ParseMotionPlanText(ReadFileBytes(path), path.string());
}

void ValidateMotionPlan(MotionPlan& plan, const Scene& scene, int object, const std::string& what) {
  if (plan.steps.empty()) throw Error(fmt::format("{}: the plan has no steps (rotate_self, rotate_wref, "
                                                  "translate_tar_obj or translate_direc_axis lines)",
                                                  what));
  std::vector<int> ok_ids;
  for (const auto& o : scene.objects)
    if (o.ok) ok_ids.push_back(o.id);
  const auto known = [&](int id) { return std::find(ok_ids.begin(), ok_ids.end(), id) != ok_ids.end(); };
  const std::string objects = fmt::format("{}", fmt::join(ok_ids, ", "));
  if (object < 0) object = plan.manipulating_object >= 0 ? plan.manipulating_object : plan.steps.front().object;
  if (!known(object))
    throw Error(fmt::format("{}: manipulating object {} is not a reconstructed object of the scene (objects: {})", what,
                            object, objects));
  plan.manipulating_object = object;
  for (const PlanStep& s : plan.steps) {
    const std::string where = s.line > 0 ? fmt::format("{} line {} (step {})", what, s.line, s.index + 1)
                                         : fmt::format("{} step {}", what, s.index + 1);
    const auto fail = [&](const std::string& problem) {
      throw Error(fmt::format("{}: {}: {}", where, ToString(s.kind), problem));
    };
    const auto check = [&](int id, const char* role) {
      if (!known(id)) fail(fmt::format("{} {} is not a reconstructed object of the scene (objects: {})", role, id, objects));
    };
    check(s.object, "object");
    if (s.object != object)
      fail(fmt::format("moves object {}, but the manipulating object is {}", s.object, object));
    switch (s.kind) {
      case ManipulationKind::kRotateSelf:
        if (s.self_axis < 0 || s.self_axis > 2) fail("axis must be x, y or z");
        break;
      case ManipulationKind::kRotateWref:
        check(s.target, "target");
        if (s.target == object) fail(fmt::format("the target is the manipulating object {} itself", object));
        if (s.relative_axis == RelativeAxis::kRoll && s.fixed != FixedRotation::kNone)
          fail("fixed_towards / fixed_back apply to pitch and yaw, not roll: give roll in degrees");
        break;
      case ManipulationKind::kTranslateTarObj:
        check(s.target, "target");
        if (s.target == object) fail(fmt::format("the target is the manipulating object {} itself", object));
        break;
      case ManipulationKind::kTranslateDirecAxis:
        check(s.ref1, "reference 1");
        check(s.ref2, "reference 2");
        if (s.ref1 == s.ref2) fail(fmt::format("reference 1 and reference 2 are both object {}", s.ref1));
        break;
    }
    if (!std::isfinite(s.angle_deg) || !s.offset_cm.allFinite() || !std::isfinite(s.distance_cm))
      fail("a value is not a finite number");
  }
}

}  // namespace spatialpin

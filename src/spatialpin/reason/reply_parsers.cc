#include "spatialpin/reason/reply_parsers.h"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <map>
#include <optional>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/reason/answer_parse.h"
#include "spatialpin/reason/reply_text.h"
#include "spatialpin/util/bounded_text.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

namespace {

using reply::CleanLine;
using reply::CleanLines;
using reply::Fail;
using reply::IsRefusal;
using reply::JoinNonEmpty;
using reply::kIcase;
using reply::LastLabelled;
using reply::Lower;
using reply::Trim;


// ---- objects --------------------------------------------------------------

struct PendingObject {
  std::optional<int> index;
  std::string name, color, texture, location;
  std::string fallback_name;  // the header's free text, used when no name= field comes
  std::string free_text;      // the whole free text of a header without fields
};

enum class Field { kName, kColor, kTexture, kLocation, kIndex, kNone };

Field FieldOf(std::string key) {
  key = Lower(Trim(key));
  static const std::map<std::string, Field> kFields = {
      {"name", Field::kName},         {"object name", Field::kName},    {"object", Field::kName},
      {"item", Field::kName},         {"color", Field::kColor},         {"colour", Field::kColor},
      {"colors", Field::kColor},      {"colours", Field::kColor},       {"texture", Field::kTexture},
      {"material", Field::kTexture},  {"surface", Field::kTexture},     {"location", Field::kLocation},
      {"position", Field::kLocation}, {"2d location", Field::kLocation}, {"index", Field::kIndex},
      {"idx", Field::kIndex},         {"id", Field::kIndex},            {"#", Field::kIndex},
      {"no", Field::kIndex},          {"no.", Field::kIndex},           {"obj", Field::kIndex},
      {"obj idx", Field::kIndex},     {"object idx", Field::kIndex},    {"object index", Field::kIndex}};
  const auto it = kFields.find(key);
  return it == kFields.end() ? Field::kNone : it->second;
}

void SetField(PendingObject& o, Field f, const std::string& value) {
  switch (f) {
    case Field::kName: o.name = value; break;
    case Field::kColor: o.color = value; break;
    case Field::kTexture: o.texture = value; break;
    case Field::kLocation: o.location = value; break;
    default: break;
  }
}

std::string CleanValue(std::string_view v) { return Trim(v, " \t;,|.\"'"); }

// The `key=value` / `Key: value` fields of one line, in order. Values run to
// the next key, so commas inside a location survive. `at_start` tells whether
// the line begins with a key (else the fields sit in prose).
std::vector<std::pair<Field, std::string>> KeyedFields(const std::string& text, bool* at_start = nullptr) {
  static const std::regex kKey(
      R"((?:^|[\s;,|(])(name|object name|colou?rs?|texture|material|surface|2d location|location|position)\s*[=:])",
      kIcase);
  std::vector<std::pair<Field, std::string>> fields;
  std::vector<std::smatch> keys;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kKey); it != std::sregex_iterator(); ++it)
    keys.push_back(*it);
  if (at_start) *at_start = !keys.empty() && Trim(text.substr(0, keys[0].position(1))).empty();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::size_t begin = keys[k].position(0) + keys[k].length(0);
    const std::size_t end = k + 1 < keys.size() ? keys[k + 1].position(0) : text.size();
    std::string value = CleanValue(std::string_view(text).substr(begin, end - begin));
    // "the objects, by name:" is prose, not an empty field.
    if (!value.empty()) fields.emplace_back(FieldOf(keys[k][1].str()), std::move(value));
  }
  return fields;
}

// The paper's own format: "<name> of color <c>, texture <t> at location <l>".
bool ParseSentence(const std::string& text, PendingObject& o) {
  static const std::regex kSentence(
      R"(^(.*?)\s+of\s+colou?rs?\s+(.*?),?\s+(?:texture|material)\s+(.*?)\s+at\s+(?:the\s+)?(?:location\s+)?(.*)$)",
      kIcase);
  std::smatch m;
  if (!std::regex_match(text, m, kSentence)) return false;
  o.name = CleanValue(m[1].str());
  o.color = CleanValue(m[2].str());
  o.texture = CleanValue(m[3].str());
  o.location = CleanValue(m[4].str());
  return true;
}

// "Object 3: ...", "Obj #3 - ...", "Object idx 3 (mug): ..." -> (3, rest).
std::optional<std::pair<int, std::string>> ObjectHeader(const std::string& line) {
  static const std::regex kHeader(
      R"(^obj(?:ect)?\.?\s*(?:idx|index|no\.?|number)?\s*#?\s*(\d+)\s*($|[:.)(|,=]|-|–|—)(.*)$)", kIcase);
  static const std::regex kListed(R"(^(\d+)\s*[.):]\s+(.*)$)");
  std::smatch m;
  if (std::regex_match(line, m, kHeader)) {
    std::string rest = m[3].str();
    if (m[2].str() == "(") rest = "(" + rest;
    return std::make_pair(ToInt(m[1].str(), "object index"), Trim(rest, " \t:-"));
  }
  if (std::regex_match(line, m, kListed)) {
    const std::string rest = m[2].str();
    if (auto inner = ObjectHeader(rest)) return inner;
    return std::make_pair(ToInt(m[1].str(), "object index"), rest);
  }
  return std::nullopt;
}

void ApplyHeaderRest(std::string rest, PendingObject& o) {
  static const std::regex kParenName(R"(^\(([^)]*)\)\s*[:.\-]?\s*(.*)$)");
  std::smatch m;
  if (std::regex_match(rest, m, kParenName)) {
    o.fallback_name = CleanValue(m[1].str());
    rest = m[2].str();
  }
  const auto fields = KeyedFields(rest);
  if (!fields.empty()) {
    for (const auto& [f, v] : fields) SetField(o, f, v);
    return;
  }
  if (ParseSentence(rest, o) || rest.empty()) return;
  // Free text: the name is what comes before a dash, colon or semicolon.
  o.free_text = CleanValue(rest);
  std::string name = rest;
  for (std::string_view sep : {" \u2014 ", " \u2013 ", " - ", ": ", "; "})
    if (const std::size_t p = name.find(sep); p != std::string::npos) name = name.substr(0, p);
  o.fallback_name = CleanValue(name);
}

std::optional<int> IndexIn(const std::string& text) {
  static const std::regex kDigits(R"(\d+)");
  std::smatch m;
  if (std::regex_search(text, m, kDigits)) return ToInt(m[0].str(), "object index");
  return std::nullopt;
}

std::vector<std::string> TableCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 1;  // after the leading '|'
  while (start < line.size()) {
    std::size_t end = line.find('|', start);
    if (end == std::string::npos) end = line.size();
    cells.push_back(Trim(line.substr(start, end - start)));
    start = end + 1;
  }
  if (!cells.empty() && cells.back().empty()) cells.pop_back();
  return cells;
}

// A markdown table under a header row that names the columns.
std::vector<PendingObject> ParseTable(const std::vector<std::string>& raw_lines) {
  std::vector<PendingObject> objects;
  std::vector<Field> columns;
  static const std::regex kRule(R"(^:?-+:?$)");
  for (const std::string& raw : raw_lines) {
    const std::string line = Trim(raw);
    if (line.empty() || line.front() != '|') continue;
    std::vector<std::string> cells = TableCells(line);
    if (std::all_of(cells.begin(), cells.end(), [](const std::string& c) { return std::regex_match(c, kRule); }))
      continue;
    for (std::string& c : cells) c = CleanLine(c);
    if (columns.empty()) {
      std::vector<Field> named;
      for (const std::string& c : cells) named.push_back(FieldOf(c));
      if (std::count(named.begin(), named.end(), Field::kName)) columns = named;
      continue;
    }
    static const std::regex kIndexCell(R"(^(?:obj(?:ect)?\.?\s*#?\s*)?\d+$)", kIcase);
    PendingObject o;
    for (std::size_t i = 0; i < cells.size() && i < columns.size(); ++i) {
      // An "Object" column may hold the index ("Object 2", "2") or the name.
      if (columns[i] == Field::kIndex || (columns[i] == Field::kName && std::regex_match(cells[i], kIndexCell)))
        o.index = IndexIn(cells[i]);
      else
        SetField(o, columns[i], CleanValue(cells[i]));
    }
    objects.push_back(o);
  }
  return objects;
}

std::string JsonString(const nlohmann::json& o, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (o.contains(k) && o[k].is_string()) return CleanValue(o[k].get<std::string>());
  return "";
}

// A JSON array of objects, bare or under "objects", anywhere in the reply.
std::vector<PendingObject> ParseJson(std::string_view reply) {
  std::vector<PendingObject> objects;
  nlohmann::json parsed;
  const std::size_t a = reply.find('['), b = reply.rfind(']');
  if (a != std::string_view::npos && b != std::string_view::npos && b > a)
    parsed = nlohmann::json::parse(reply.substr(a, b - a + 1), nullptr, false);
  if (!parsed.is_array()) {
    const std::size_t c = reply.find('{'), d = reply.rfind('}');
    if (c == std::string_view::npos || d == std::string_view::npos || d < c) return objects;
    const nlohmann::json whole = nlohmann::json::parse(reply.substr(c, d - c + 1), nullptr, false);
    if (!whole.is_object() || !whole.contains("objects") || !whole["objects"].is_array()) return objects;
    parsed = whole["objects"];
  }
  for (const nlohmann::json& item : parsed) {
    if (!item.is_object()) return {};
    PendingObject o;
    for (const char* k : {"index", "idx", "id", "object", "obj"}) {
      if (!item.contains(k)) continue;
      if (item[k].is_number_integer()) o.index = item[k].get<int>();
      if (item[k].is_string()) o.index = IndexIn(item[k].get<std::string>());
      if (o.index) break;
    }
    o.name = JsonString(item, {"name", "object_name", "label"});
    o.color = JsonString(item, {"color", "colour"});
    o.texture = JsonString(item, {"texture", "material"});
    o.location = JsonString(item, {"location", "position", "2d_location"});
    if (o.name.empty()) return {};  // not our list: read the reply as lines
    objects.push_back(o);
  }
  return objects;
}

std::vector<PendingObject> ParseObjectLines(const std::vector<std::string>& lines) {
  std::vector<PendingObject> objects;
  bool in_object = false;
  for (const std::string& line : lines) {
    if (line.empty() || line.front() == '|') continue;
    if (const auto header = ObjectHeader(line)) {
      objects.push_back({});
      objects.back().index = header->first;
      ApplyHeaderRest(header->second, objects.back());
      in_object = true;
      continue;
    }
    bool at_start = false;
    const auto fields = KeyedFields(line, &at_start);
    if (fields.empty() || !at_start) continue;  // prose
    // A name field when the current object has one already starts the next
    // object (lists of "Name: ..., Color: ..." without indices).
    const bool names_one = std::any_of(fields.begin(), fields.end(), [](const auto& f) { return f.first == Field::kName; });
    if (!in_object || (names_one && !objects.back().name.empty())) {
      objects.push_back({});
      in_object = true;
    }
    for (const auto& [f, v] : fields) SetField(objects.back(), f, v);
  }
  return objects;
}

// ---- canonicalization -------------------------------------------------------

struct AngleMention {
  ShotAngle angle;
  std::size_t position;
};

std::vector<AngleMention> AngleMentions(const std::string& text, bool synonyms) {
  struct Pattern {
    ShotAngle angle;
    std::regex re;
  };
  static const std::vector<Pattern> kPaperWords = {
      {ShotAngle::kHorizontal, std::regex(R"(\bhorizontal(ly)?\b)", kIcase)},
      {ShotAngle::kTopDown, std::regex(R"(\btop[\s_\-]*down\b)", kIcase)},
      {ShotAngle::kBottomUp, std::regex(R"(\bbottom[\s_\-]*up\b)", kIcase)}};
  static const std::vector<Pattern> kSynonyms = {
      {ShotAngle::kTopDown, std::regex(R"(\b(overhead|bird'?s?[\s\-]*eye)\b)", kIcase)},
      {ShotAngle::kBottomUp, std::regex(R"(\b(low[\s\-]*angle|worm'?s?[\s\-]*eye|from\s+below)\b)", kIcase)},
      {ShotAngle::kHorizontal,
       std::regex(R"(\b(eye[\s\-]*level|level|frontal|side[\s\-]*view|oblique|angled)\b)", kIcase)}};
  static const std::regex kNegated(R"((\bnot|n't|\bno|rather than|instead of|\bthan)\s*(a|an|the)?\s*$)", kIcase);
  std::vector<AngleMention> mentions;
  for (const Pattern& p : synonyms ? kSynonyms : kPaperWords) {
    for (auto it = std::sregex_iterator(text.begin(), text.end(), p.re); it != std::sregex_iterator(); ++it) {
      const std::size_t pos = it->position(0);
      const std::string before = text.substr(pos >= 24 ? pos - 24 : 0, pos >= 24 ? 24 : pos);
      if (!std::regex_search(before, kNegated)) mentions.push_back({p.angle, pos});
    }
  }
  return mentions;
}

// The one angle `text` concludes; nullopt when it names none, and an error
// message in `ambiguous` when it names several.
std::optional<ShotAngle> ConcludedAngle(const std::string& text, std::string& ambiguous) {
  for (bool synonyms : {false, true}) {
    const std::vector<AngleMention> mentions = AngleMentions(text, synonyms);
    std::set<ShotAngle> angles;
    for (const AngleMention& m : mentions) angles.insert(m.angle);
    if (angles.size() == 1) return *angles.begin();
    if (angles.size() > 1) {
      std::vector<std::string> names;
      for (ShotAngle a : angles) names.push_back(ToString(a));
      ambiguous = fmt::format("the conclusion names more than one shot angle ({})", fmt::join(names, ", "));
      return std::nullopt;
    }
  }
  return std::nullopt;
}


}  // namespace

std::vector<VlmObject> ParseObjectsReply(std::string_view reply) {
  constexpr std::string_view kStage = "objects";
  std::vector<PendingObject> pending = ParseJson(reply);
  if (pending.empty()) reply::CheckBounds(kStage, reply);  // the line parsers below use regexes
  std::vector<std::string> raw_lines;
  for (std::size_t s = 0, e; s <= reply.size(); s = e + 1) {
    e = reply.find('\n', s);
    if (e == std::string_view::npos) e = reply.size();
    raw_lines.emplace_back(reply.substr(s, e - s));
  }
  if (pending.empty()) pending = ParseTable(raw_lines);
  if (pending.empty()) pending = ParseObjectLines(CleanLines(reply));
  if (pending.empty()) Fail(kStage, "no object found (expected lines like \"Object 0: name=...; color=...\")", reply);

  std::vector<VlmObject> objects;
  std::set<int> seen;
  for (std::size_t i = 0; i < pending.size(); ++i) {
    const PendingObject& p = pending[i];
    VlmObject o;
    o.index = p.index.value_or(static_cast<int>(i));
    o.name = p.name.empty() ? p.fallback_name : p.name;
    o.color = p.color;
    o.texture = p.texture;
    o.location = p.location;
    if (p.color.empty() && p.texture.empty() && p.location.empty() && p.free_text != o.name) o.description = p.free_text;
    if (o.name.empty()) Fail(kStage, fmt::format("object {} has no name", o.index), reply);
    if (!seen.insert(o.index).second) Fail(kStage, fmt::format("object index {} appears twice", o.index), reply);
    objects.push_back(o);
  }
  return objects;
}

CanonicalizeReply ParseCanonicalizeReply(std::string_view reply) {
  constexpr std::string_view kStage = "canonicalize";
  reply::CheckBounds(kStage, reply);
  static const std::regex kLabels(
      R"(^((?:visual|spatial|conclusion|final answer|final conclusion|answer|(?:camera\s+)?shot angle)[a-z \-]*?)\s*(?:[:=\-]|–|—)\s*(.*)$)",
      kIcase);
  const std::vector<std::string> lines = CleanLines(reply);
  CanonicalizeReply out;
  out.visual_reasoning = LastLabelled(lines, kLabels, std::regex("^visual")).value_or("");
  out.spatial_reasoning = LastLabelled(lines, kLabels, std::regex("^spatial")).value_or("");

  std::string ambiguous;
  std::optional<ShotAngle> angle;
  if (const auto c = LastLabelled(lines, kLabels, std::regex("^(conclusion|final|answer|camera|shot)"))) {
    out.conclusion = *c;
    angle = ConcludedAngle(out.conclusion, ambiguous);
  } else {
    for (auto it = lines.rbegin(); it != lines.rend() && !angle && ambiguous.empty(); ++it) {
      if (it->empty()) continue;
      angle = ConcludedAngle(*it, ambiguous);
      if (angle) out.conclusion = *it;
    }
  }
  if (!ambiguous.empty()) Fail(kStage, ambiguous, reply);
  if (!angle) Fail(kStage, "no shot angle concluded (expected \"Conclusion: horizontal|top-down|bottom-up\")", reply);
  out.angle = *angle;
  out.quoted_lengths_m = FindLengthsM(out.spatial_reasoning.empty() ? std::string(reply) : out.spatial_reasoning);
  return out;
}

std::string ParseContextReply(std::string_view reply) {
  constexpr std::string_view kStage = "context";
  reply::CheckBounds(kStage, reply);
  std::vector<std::string> lines = CleanLines(reply);
  static const std::regex kLabel(R"(^(?:spatial\s+)?(?:context|summary|scene summary|layout)\s*:\s*(.*)$)", kIcase);
  for (std::string& l : lines) {
    std::smatch m;
    if (std::regex_match(l, m, kLabel)) l = m[1].str();
  }
  const std::string text = JoinNonEmpty(lines, "\n");
  if (text.empty()) Fail(kStage, "the reply holds no context paragraph", reply);
  if (IsRefusal(text)) Fail(kStage, "the model declined to describe the scene", reply);
  return text;
}

VlmAnswer ParseAnswerReply(std::string_view reply) {
  constexpr std::string_view kStage = "answer";
  reply::CheckBounds(kStage, reply);
  static const std::regex kLabels(R"(^((?:final\s+)?answer|reasoning|explanation|justification)\s*:\s*(.*)$)", kIcase);
  const std::vector<std::string> lines = CleanLines(reply);
  VlmAnswer out;
  out.reply = std::string(reply);
  out.reasoning = LastLabelled(lines, kLabels, std::regex("^(reasoning|explanation|justification)")).value_or("");
  out.answer = LastLabelled(lines, kLabels, std::regex("answer$")).value_or(JoinNonEmpty(lines, " "));
  if (out.answer.empty()) Fail(kStage, "the reply holds no answer", reply);
  if (IsRefusal(out.answer)) Fail(kStage, "the model declined to answer", reply);
  return out;
}

std::vector<double> FindLengthsM(std::string_view text) {
  std::vector<double> lengths;
  for (const ParsedQuantity& q : FindQuantities(text, Dimension::kLength, QuantityRanges::kEach))
    lengths.push_back(q.value_si);
  return lengths;
}

}  // namespace spatialpin

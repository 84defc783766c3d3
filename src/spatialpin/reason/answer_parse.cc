#include "spatialpin/reason/answer_parse.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <set>

namespace spatialpin {
namespace {

// A reply split into numbers, lower-case words and single punctuation marks.
struct Token {
  enum Kind { kNumber, kWord, kMark } kind;
  std::string text;
  double number = 0;
};

std::string Normalise(std::string_view reply) {
  std::string s;
  s.reserve(reply.size());
  for (size_t i = 0; i < reply.size(); ++i) {
    const auto c = static_cast<unsigned char>(reply[i]);
    // The UTF-8 marks models use for degrees, primes and dashes.
    auto next_is = [&](std::string_view seq) { return reply.substr(i, seq.size()) == seq; };
    if (next_is("\xC2\xB0")) { s += " deg "; ++i; continue; }
    if (next_is("\xE2\x80\xB2") || next_is("\xE2\x80\x99")) { s += '\''; i += 2; continue; }
    if (next_is("\xE2\x80\xB3") || next_is("\xE2\x80\x9D")) { s += '"'; i += 2; continue; }
    if (next_is("\xE2\x80\x93") || next_is("\xE2\x80\x94")) { s += '-'; i += 2; continue; }
    s += static_cast<char>(std::tolower(c));
  }
  return s;
}

// A comma at `j` followed by exactly three digits.
bool ThousandsSeparator(const std::string& s, size_t j) {
  auto digit = [&](size_t k) { return k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])); };
  return digit(j + 1) && digit(j + 2) && digit(j + 3) && !digit(j + 4);
}

std::vector<Token> Tokenise(std::string_view reply) {
  const std::string s = Normalise(reply);
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) { ++i; continue; }
    // A '-' right before a digit is a sign where no word or number ends
    // just before it ("from -12.5 cm"); in "20-30 cm" it joins a range.
    const bool sign = c == '-' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])) &&
                      (i == 0 || !std::isalnum(static_cast<unsigned char>(s[i - 1])));
    const bool starts_number = sign || std::isdigit(static_cast<unsigned char>(c)) ||
                               (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])));
    if (starts_number) {
      std::string digits = sign ? "-" : "";
      size_t j = sign ? i + 1 : i;
      bool seen_point = false;
      while (j < s.size()) {
        const char d = s[j];
        if (std::isdigit(static_cast<unsigned char>(d))) {
          digits += d;
        } else if (d == '.' && !seen_point && j + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[j + 1]))) {
          digits += d;
          seen_point = true;
        } else if (d == ',' && !seen_point && ThousandsSeparator(s, j)) {
          // "1,200", not a list comma ("1, 2").
        } else {
          break;
        }
        ++j;
      }
      // strtod, not stod: 400 digits in a reply are a huge number (inf), not an internal error.
      double value = std::strtod(digits.c_str(), nullptr);
      // A fraction "1/2".
      if (j + 1 < s.size() && s[j] == '/' && std::isdigit(static_cast<unsigned char>(s[j + 1]))) {
        size_t k = j + 1;
        std::string den;
        while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) den += s[k++];
        if (const double d = std::strtod(den.c_str(), nullptr); d > 0) {
          value /= d;
          j = k;
        }
      }
      tokens.push_back({Token::kNumber, s.substr(i, j - i), value});
      i = j;
    } else if (std::isalpha(static_cast<unsigned char>(c))) {
      size_t j = i;
      while (j < s.size() && std::isalpha(static_cast<unsigned char>(s[j]))) ++j;
      tokens.push_back({Token::kWord, s.substr(i, j - i)});
      i = j;
    } else {
      tokens.push_back({Token::kMark, std::string(1, c)});
      ++i;
    }
  }
  return tokens;
}

bool IsWord(const std::vector<Token>& t, size_t i, std::string_view w) {
  return i < t.size() && t[i].kind == Token::kWord && t[i].text == w;
}
bool IsMark(const std::vector<Token>& t, size_t i, char m) {
  return i < t.size() && t[i].kind == Token::kMark && t[i].text[0] == m;
}

const std::map<std::string, double>& NumberWords() {
  static const std::map<std::string, double> words = {
      {"zero", 0},      {"one", 1},        {"two", 2},       {"three", 3},     {"four", 4},
      {"five", 5},      {"six", 6},        {"seven", 7},     {"eight", 8},     {"nine", 9},
      {"ten", 10},      {"eleven", 11},    {"twelve", 12},   {"thirteen", 13}, {"fourteen", 14},
      {"fifteen", 15},  {"sixteen", 16},   {"seventeen", 17}, {"eighteen", 18}, {"nineteen", 19},
      {"twenty", 20},   {"thirty", 30},    {"forty", 40},    {"fifty", 50},    {"sixty", 60},
      {"seventy", 70},  {"eighty", 80},    {"ninety", 90}};
  return words;
}

// Past "of a", "of an", "a", "an" at `i`: in "half a meter" the article
// belongs to the unit.
size_t SkipArticle(const std::vector<Token>& t, size_t i) {
  if (IsWord(t, i, "of")) ++i;
  if (IsWord(t, i, "a") || IsWord(t, i, "an")) ++i;
  return i;
}

// A number spelt in words starting at `i` ("two hundred and five", "one and a
// half", "half a", "a quarter", "a" before a unit); sets `end` past it.
std::optional<double> WordNumber(const std::vector<Token>& t, size_t i, size_t& end) {
  const auto& words = NumberWords();
  auto fraction_at = [&](size_t k, size_t& after) -> std::optional<double> {
    // "half", "a half", "a quarter", "three quarters" handled by the caller.
    size_t j = k;
    if (IsWord(t, j, "a") || IsWord(t, j, "an")) ++j;
    if (IsWord(t, j, "half")) { after = j + 1; return 0.5; }
    if (IsWord(t, j, "quarter")) { after = j + 1; return 0.25; }
    return std::nullopt;
  };
  size_t j = i;
  double value = 0;
  bool any = false;
  while (j < t.size() && t[j].kind == Token::kWord) {
    auto it = words.find(t[j].text);
    if (it != words.end()) {
      value += it->second;
      any = true;
      ++j;
      if (IsMark(t, j, '-') && j + 1 < t.size() && words.count(t[j + 1].text)) ++j;  // "twenty-five"
    } else if (any && t[j].text == "hundred") {
      value = (value == 0 ? 1 : value) * 100;
      ++j;
    } else if (any && t[j].text == "and" && j + 1 < t.size() && words.count(t[j + 1].text) &&
               t[j + 1].text != "one") {
      ++j;  // "two hundred and five"
    } else {
      break;
    }
  }
  if (any) {
    size_t after = 0;
    if (IsWord(t, j, "and")) {
      if (auto f = fraction_at(j + 1, after)) {  // "one and a half"
        end = after;
        return value + *f;
      }
    }
    if (IsWord(t, j, "point") && j + 1 < t.size()) {  // "one point five"
      if (t[j + 1].kind == Token::kNumber) {
        end = j + 2;
        return value + t[j + 1].number / std::pow(10.0, static_cast<double>(t[j + 1].text.size()));
      }
      auto it = words.find(t[j + 1].text);
      if (it != words.end() && it->second < 10) {
        end = j + 2;
        return value + it->second / 10;
      }
    }
    if (IsWord(t, j, "quarters")) {  // "three quarters (of a)"
      end = SkipArticle(t, j + 1);
      return value / 4;
    }
    end = j;
    return value;
  }
  size_t after = 0;
  if (auto f = fraction_at(i, after)) {
    end = SkipArticle(t, after);  // "half a meter"
    return *f;
  }
  if (IsWord(t, i, "a") || IsWord(t, i, "an")) {  // "a meter", "a foot"
    end = i + 1;
    return 1.0;
  }
  return std::nullopt;
}

struct UnitInfo {
  Dimension dimension;
  double si;
};

const std::map<std::string, UnitInfo>& Units() {
  static const std::map<std::string, UnitInfo> units = [] {
    std::map<std::string, UnitInfo> u;
    auto add = [&](std::initializer_list<const char*> names, Dimension d, double si) {
      for (const char* n : names) u[n] = {d, si};
    };
    add({"mm", "millimeter", "millimeters", "millimetre", "millimetres"}, Dimension::kLength, 0.001);
    add({"cm", "cms", "centimeter", "centimeters", "centimetre", "centimetres"}, Dimension::kLength, 0.01);
    add({"dm", "decimeter", "decimeters", "decimetre", "decimetres"}, Dimension::kLength, 0.1);
    add({"m", "meter", "meters", "metre", "metres"}, Dimension::kLength, 1.0);
    add({"km", "kilometer", "kilometers", "kilometre", "kilometres"}, Dimension::kLength, 1000.0);
    add({"in", "inch", "inches", "\""}, Dimension::kLength, 0.0254);
    add({"ft", "foot", "feet", "'"}, Dimension::kLength, 0.3048);
    add({"yd", "yard", "yards"}, Dimension::kLength, 0.9144);
    add({"deg", "degs", "degree", "degrees"}, Dimension::kAngle, std::numbers::pi / 180);
    add({"rad", "rads", "radian", "radians"}, Dimension::kAngle, 1.0);
    return u;
  }();
  return units;
}

// The unit at token `i`, if any; "in" is the preposition, not inches, when a
// determiner or a noun phrase follows ("5 in the box", "3 in total").
std::optional<std::pair<std::string, UnitInfo>> UnitAt(const std::vector<Token>& t, size_t i, size_t& end) {
  if (i >= t.size() || t[i].kind == Token::kNumber) return std::nullopt;
  const auto& units = Units();
  auto it = units.find(t[i].text);
  if (it == units.end()) return std::nullopt;
  static const std::set<std::string> after_preposition = {
      "the", "a", "an", "this", "that", "these", "those", "it", "its", "their", "my", "our", "each", "all",
      "front", "total", "height", "width", "length", "depth", "diameter", "size", "order", "between", "terms"};
  if (t[i].text == "in" && i + 1 < t.size() && t[i + 1].kind == Token::kWord && after_preposition.count(t[i + 1].text))
    return std::nullopt;
  end = i + 1;
  return *it;
}

// Words that make the next number an object's index, not a measurement.
bool IndexWord(const std::vector<Token>& t, size_t i) {
  if (i == 0) return false;
  const Token& p = t[i - 1];
  if (p.kind == Token::kMark) return p.text == "#" || p.text == "[";
  static const std::set<std::string> words = {"object", "obj", "objects", "region", "item", "no", "number", "id"};
  return words.count(p.text) > 0;
}

struct Found {
  double value = 0;  // in the unit below
  std::optional<std::pair<std::string, UnitInfo>> unit;
  size_t begin = 0, end = 0;
};

// A number in digits or words at `i`.
std::optional<double> NumberAt(const std::vector<Token>& t, size_t i, size_t& end) {
  if (i < t.size() && t[i].kind == Token::kNumber) {
    end = i + 1;
    return t[i].number;
  }
  return WordNumber(t, i, end);
}

std::vector<Found> FindQuantities(const std::vector<Token>& t, QuantityRanges ranges) {
  std::vector<Found> found;
  size_t i = 0;
  while (i < t.size()) {
    size_t end = 0;
    auto number = NumberAt(t, i, end);
    if (!number || IndexWord(t, i)) {
      ++i;
      continue;
    }
    // The bare article "a" is a number only when a unit follows.
    const bool article = t[i].kind == Token::kWord && (t[i].text == "a" || t[i].text == "an") && end == i + 1;
    Found f{*number, std::nullopt, i, end};
    size_t unit_end = 0;
    if (auto unit = UnitAt(t, end, unit_end)) {
      f.unit = unit;
      f.end = unit_end;
      // 5'3" or "5 feet 3 inches".
      if (unit->second.si == 0.3048) {
        size_t inch_end = 0, inch_unit_end = 0;
        if (auto inches = NumberAt(t, unit_end, inch_end)) {
          if (auto u2 = UnitAt(t, inch_end, inch_unit_end); u2 && u2->second.si == 0.0254) {
            f.value = f.value + *inches / 12.0;
            f.end = inch_unit_end;
          }
        }
      }
    } else if (article) {
      ++i;
      continue;
    }
    // A range: "20-30 cm", "20 to 30 cm", "between 1 and 2 m".
    const size_t sep = f.end;
    const bool between = i > 0 && IsWord(t, i - 1, "between");
    if (IsMark(t, sep, '-') || IsWord(t, sep, "to") || (between && IsWord(t, sep, "and"))) {
      size_t second_end = 0;
      if (auto second = NumberAt(t, sep + 1, second_end)) {
        size_t u_end = 0;
        auto unit2 = UnitAt(t, second_end, u_end);
        if (unit2 || f.unit) {
          const auto unit = unit2 ? unit2 : f.unit;
          const double first_in_unit = f.unit ? f.value * f.unit->second.si / unit->second.si : f.value;
          f.unit = unit;
          f.end = unit2 ? u_end : second_end;
          if (ranges == QuantityRanges::kEach) {
            found.push_back({first_in_unit, unit, f.begin, f.end});
            f.value = *second;
          } else {
            f.value = (first_in_unit + *second) / 2;
          }
        }
      }
    }
    found.push_back(f);
    i = std::max(f.end, i + 1);
  }
  return found;
}

}  // namespace

std::optional<double> UnitToSi(std::string_view unit, Dimension dimension) {
  std::string u(unit);
  std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::tolower(c); });
  auto it = Units().find(u);
  if (it == Units().end() || it->second.dimension != dimension) return std::nullopt;
  return it->second.si;
}

std::vector<ParsedQuantity> FindQuantities(std::string_view text, Dimension dimension, QuantityRanges ranges) {
  std::vector<ParsedQuantity> out;
  for (const Found& f : FindQuantities(Tokenise(text), ranges))
    if (f.unit && f.unit->second.dimension == dimension) out.push_back({f.value * f.unit->second.si, f.unit->first});
  return out;
}

std::optional<ParsedQuantity> ParseQuantity(std::string_view reply, Dimension dimension, std::string_view default_unit) {
  const auto tokens = Tokenise(reply);
  const auto found = FindQuantities(tokens, QuantityRanges::kMidpoint);
  for (const Found& f : found) {
    if (f.unit && f.unit->second.dimension == dimension) return ParsedQuantity{f.value * f.unit->second.si, f.unit->first};
  }
  if (default_unit.empty()) return std::nullopt;
  const auto si = UnitToSi(default_unit, dimension);
  if (!si) return std::nullopt;
  for (const Found& f : found) {
    if (!f.unit && tokens[f.begin].kind == Token::kNumber) return ParsedQuantity{f.value * *si, ""};
  }
  return std::nullopt;
}

std::optional<bool> ParseYesNo(std::string_view reply) {
  const auto t = Tokenise(reply);
  static const std::set<std::string> yes = {"yes", "yeah", "yep", "correct", "true", "indeed", "affirmative"};
  static const std::set<std::string> no = {"no", "nope", "not", "false", "incorrect", "neither", "never"};
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i].kind != Token::kWord) continue;
    if (yes.count(t[i].text)) return true;
    if (no.count(t[i].text)) return false;
    // "isn't", "doesn't": the tokeniser splits them into "isn", "'", "t".
    if (IsMark(t, i + 1, '\'') && IsWord(t, i + 2, "t") && t[i].text.size() > 1 && t[i].text.back() == 'n') return false;
  }
  return std::nullopt;
}

namespace {

// Token positions where each candidate is named, earliest first.
std::vector<std::pair<size_t, int>> Mentions(const std::vector<Token>& t, const std::vector<ObjectName>& candidates) {
  std::vector<std::pair<size_t, int>> mentions;
  std::set<int> ids;
  for (const auto& c : candidates) ids.insert(c.id);
  // By index: "object 2", "obj #2", "[2]", "region 2".
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i].kind != Token::kNumber || !IndexWord(t, i)) continue;
    const double v = t[i].number;
    if (v == std::floor(v) && ids.count(static_cast<int>(v))) mentions.push_back({i, static_cast<int>(v)});
  }
  // By name: the whole name, else its last word (the noun) when no other
  // candidate's name ends with that word.
  auto words_of = [](const std::string& name) {
    std::vector<std::string> w;
    for (const Token& tok : Tokenise(name))
      if (tok.kind == Token::kWord) w.push_back(tok.text);
    return w;
  };
  std::map<std::string, int> noun_count;
  for (const auto& c : candidates) {
    const auto w = words_of(c.name);
    if (!w.empty()) ++noun_count[w.back()];
  }
  auto singular = [](const std::string& w) { return w.size() > 2 && w.back() == 's' ? w.substr(0, w.size() - 1) : w; };
  for (const auto& c : candidates) {
    const auto w = words_of(c.name);
    if (w.empty()) continue;
    std::optional<size_t> at;
    for (size_t i = 0; i + w.size() <= t.size() && !at; ++i) {
      bool all = true;
      for (size_t k = 0; k < w.size() && all; ++k) all = IsWord(t, i + k, w[k]);
      if (all) at = i;
    }
    if (!at && noun_count[w.back()] == 1) {
      for (size_t i = 0; i < t.size() && !at; ++i)
        if (t[i].kind == Token::kWord && singular(t[i].text) == singular(w.back())) at = i;
    }
    if (at) mentions.push_back({*at, c.id});
  }
  std::sort(mentions.begin(), mentions.end());
  return mentions;
}

}  // namespace

std::optional<int> ParseObjectChoice(std::string_view reply, const std::vector<ObjectName>& candidates) {
  const auto t = Tokenise(reply);
  for (const Token& tok : t)
    if (tok.kind == Token::kWord && (tok.text == "neither" || tok.text == "both")) return std::nullopt;
  const auto mentions = Mentions(t, candidates);
  if (mentions.empty()) return std::nullopt;
  return mentions.front().second;
}

std::vector<int> ParseObjectList(std::string_view reply, const std::vector<ObjectName>& candidates) {
  std::vector<int> ids;
  for (const auto& [pos, id] : Mentions(Tokenise(reply), candidates))
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  return ids;
}

std::optional<int> ParseCount(std::string_view reply) {
  const auto t = Tokenise(reply);
  for (size_t i = 0; i < t.size(); ++i) {
    if (IndexWord(t, i)) continue;
    if (t[i].kind == Token::kNumber) {
      if (t[i].number >= 0 && t[i].number == std::floor(t[i].number)) return static_cast<int>(t[i].number);
      continue;
    }
    if (IsWord(t, i, "none") || IsWord(t, i, "no")) return 0;
    auto it = NumberWords().find(t[i].text);
    if (t[i].kind == Token::kWord && it != NumberWords().end()) {
      size_t end = 0;
      return static_cast<int>(*WordNumber(t, i, end));
    }
  }
  return std::nullopt;
}

std::optional<std::string> ParseDirection(std::string_view reply) {
  const auto t = Tokenise(reply);
  static const std::map<std::string, std::string> words = {
      {"left", "left"},     {"right", "right"},   {"front", "front"},   {"closer", "front"},
      {"nearer", "front"},  {"behind", "behind"}, {"farther", "behind"}, {"further", "behind"},
      {"back", "behind"},   {"above", "above"},   {"over", "above"},    {"top", "above"},
      {"higher", "above"},  {"below", "below"},   {"under", "below"},   {"beneath", "below"},
      {"underneath", "below"}, {"lower", "below"}};
  for (const Token& tok : t) {
    if (tok.kind != Token::kWord) continue;
    auto it = words.find(tok.text);
    if (it != words.end()) return it->second;
  }
  return std::nullopt;
}

}  // namespace spatialpin

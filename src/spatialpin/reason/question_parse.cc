#include "spatialpin/reason/question_parse.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "spatialpin/util/bounded_text.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// A word of the question (lower case), '@' for an object reference once the
// references are masked, or one of , ; : (clause boundaries).
struct QuestionToken {
  std::string w;
};
using Tokens = std::vector<QuestionToken>;

Tokens Tokenize(std::string_view text) {
  Tokens out;
  std::string word;
  const auto flush = [&] {
    if (!word.empty()) out.push_back({word});
    word.clear();
  };
  for (const char raw : text) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(raw)));
    if (std::isalnum(static_cast<unsigned char>(c))) {
      word += c;
    } else {
      flush();
      if (c == '#' || c == ',' || c == ';' || c == ':') out.push_back({std::string(1, c)});
    }
  }
  flush();
  return out;
}

bool IsDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

// Words of a description that say nothing about which object it is.
bool IsFiller(const std::string& w) {
  static const std::set<std::string> words = {"a",  "an",   "the", "of",    "and", "or",   "to", "is",
                                              "on", "in",   "at",  "with",  "its", "one",  "it", "side",
                                              "by", "from", "for", "that",  "this"};
  return words.contains(w);
}

// A colour before a head noun must be the object's own: "the blue box" is no "red box".
bool IsColour(const std::string& w) {
  static const std::set<std::string> words = {"red",   "green", "blue",  "yellow", "orange", "purple", "white",
                                              "black", "brown", "pink",  "grey",   "gray",   "cyan",   "magenta",
                                              "violet", "beige", "silver", "gold"};
  return words.contains(w);
}

bool IsObjectWord(const std::string& w) { return w == "object" || w == "obj" || w == "item"; }

std::optional<int> OrdinalWord(const std::string& w) {
  static const std::vector<std::string> words = {"zeroth", "first",   "second", "third", "fourth", "fifth",
                                                 "sixth",  "seventh", "eighth", "ninth", "tenth"};
  const auto it = std::find(words.begin(), words.end(), w);
  if (it == words.end()) return std::nullopt;
  return static_cast<int>(it - words.begin());
}

// "2nd", "3rd", "11th" -> the number.
std::optional<int> OrdinalNumber(const std::string& w) {
  if (w.size() < 3) return std::nullopt;
  const std::string digits = w.substr(0, w.size() - 2), suffix = w.substr(w.size() - 2);
  if (!IsDigits(digits) || (suffix != "st" && suffix != "nd" && suffix != "rd" && suffix != "th")) return std::nullopt;
  return ToInt(digits, "question: ordinal");
}

std::string SceneObjectList(const Scene& scene) {
  std::string list;
  for (const auto& o : scene.objects) list += fmt::format("{}{} {}", list.empty() ? "" : ", ", o.id, o.name);
  return list.empty() ? "none" : list;
}

// A reference to an object: tokens [begin, end) name object `id`.
struct Mention {
  int id = 0;
  size_t begin = 0, end = 0;
};

struct NamedObject {
  int id = 0;
  Tokens name;
  std::set<std::string> vocabulary;  // name words and the description's telling words
};

std::vector<NamedObject> NamedObjects(const Scene& scene) {
  std::vector<NamedObject> out;
  for (const auto& o : scene.objects) {
    NamedObject n{o.id, Tokenize(o.name), {}};
    if (n.name.empty()) continue;
    for (const auto& t : n.name) n.vocabulary.insert(t.w);
    for (const auto& t : Tokenize(o.description))
      if (!IsFiller(t.w)) n.vocabulary.insert(t.w);
    out.push_back(std::move(n));
  }
  return out;
}

class MentionFinder {
 public:
  MentionFinder(const std::string& question, const Scene& scene)
      : quoted_(Excerpt(question, 200)), scene_(scene), tokens_(Tokenize(CheckedQuestion(question))) {
    if (tokens_.empty()) throw Error("question: is empty (no words)");
  }

  std::vector<Mention> Find() {
    FindNumbered();
    FindNamed();
    std::sort(mentions_.begin(), mentions_.end(), [](const Mention& a, const Mention& b) { return a.begin < b.begin; });
    return mentions_;
  }
  const Tokens& tokens() const { return tokens_; }

 private:
  // Every loop below is at most quadratic in the words; the cap keeps that small.
  static std::string_view CheckedQuestion(std::string_view question) {
    if (const auto problem = TextBoundsProblem(question, kMaxQuestionBytes, kMaxQuestionBytes))
      throw Error(fmt::format("question '{}': {}", Excerpt(question, 200), *problem));
    return question;
  }

  const std::string& W(size_t i) const {
    static const std::string none;
    return i < tokens_.size() ? tokens_[i].w : none;
  }

  void AddNumbered(int id, size_t begin, size_t end) {
    if (!scene_.Find(id))
      throw Error(fmt::format("question '{}': object {} is not in the scene (objects: {})", quoted_, id,
                              SceneObjectList(scene_)));
    mentions_.push_back({id, begin, end});
  }

  // object 2, obj 2, obj2, object #2, object no 2, object number 2, #2, the 2nd object, the second object.
  void FindNumbered() {
    for (size_t i = 0; i < tokens_.size(); ++i) {
      const std::string& w = W(i);
      if (IsObjectWord(w)) {
        size_t j = i + 1;
        if (W(j) == "#" || W(j) == "no" || W(j) == "number") ++j;
        if (IsDigits(W(j))) {
          AddNumbered(ToInt(W(j), "question: object number"), i, j + 1);
          i = j;
        }
        continue;
      }
      for (const char* prefix : {"object", "obj"}) {
        const std::string_view p(prefix);
        if (w.size() > p.size() && w.starts_with(p) && IsDigits(std::string_view(w).substr(p.size()))) {
          AddNumbered(ToInt(w.substr(p.size()), "question: object number"), i, i + 1);
          break;
        }
      }
      if (w == "#" && IsDigits(W(i + 1))) {
        AddNumbered(ToInt(W(i + 1), "question: object number"), i, i + 2);
        ++i;
        continue;
      }
      std::optional<int> ordinal = OrdinalNumber(w);
      if (!ordinal) ordinal = OrdinalWord(w);
      if (ordinal && IsObjectWord(W(i + 1))) {
        AddNumbered(*ordinal, i, i + 2);
        ++i;
      }
    }
  }

  bool Numbered(size_t i) const {
    return std::any_of(mentions_.begin(), mentions_.end(), [&](const Mention& m) { return i >= m.begin && i < m.end; });
  }

  // Names: the head noun (a name's last word) preceded by words of that
  // object's name or description; the longest such run wins, then an object
  // whose whole name it covers.
  void FindNamed() {
    const std::vector<NamedObject> named = NamedObjects(scene_);
    std::vector<Mention> found;
    for (size_t p = 0; p < tokens_.size(); ++p) {
      if (Numbered(p)) continue;
      struct Candidate {
        const NamedObject* object;
        size_t extent;     // words matched before the head
        bool whole_name;
      };
      std::vector<Candidate> candidates;
      for (const auto& o : named) {
        if (o.name.back().w != W(p)) continue;
        size_t extent = 0;
        while (extent < p && !Numbered(p - extent - 1) && o.vocabulary.contains(W(p - extent - 1))) ++extent;
        if (extent < p && IsColour(W(p - extent - 1))) continue;
        // The whole name when its words are the run's last words.
        bool whole = o.name.size() <= extent + 1;
        for (size_t k = 0; whole && k < o.name.size(); ++k) whole = o.name[o.name.size() - 1 - k].w == W(p - k);
        candidates.push_back({&o, extent, whole});
      }
      if (candidates.empty()) continue;
      size_t longest = 0;
      for (const auto& c : candidates) longest = std::max(longest, c.extent);
      std::erase_if(candidates, [&](const Candidate& c) { return c.extent < longest; });
      if (candidates.size() > 1 && std::any_of(candidates.begin(), candidates.end(), [](auto& c) { return c.whole_name; }))
        std::erase_if(candidates, [](const Candidate& c) { return !c.whole_name; });
      if (candidates.size() > 1) {
        std::string phrase, which;
        for (size_t k = p - longest; k <= p; ++k) phrase += (phrase.empty() ? "" : " ") + W(k);
        for (const auto& c : candidates)
          which += fmt::format("{}object {} ({})", which.empty() ? "" : " or ", c.object->id,
                               scene_.Find(c.object->id)->name);
        throw Error(fmt::format("question '{}': '{}' could be {}; name it in full or as 'object <id>'", quoted_,
                                Excerpt(phrase), which));
      }
      found.push_back({candidates[0].object->id, p - longest, p + 1});
    }
    // In "the dresser mirror" the word "dresser" also heads the dresser's
    // name; the longer mention around it is the one meant.
    const std::vector<Mention> all = found;
    std::erase_if(found, [&](const Mention& m) {
      return std::any_of(all.begin(), all.end(), [&](const Mention& o) {
        return o.begin <= m.begin && m.end <= o.end && o.end - o.begin > m.end - m.begin;
      });
    });
    mentions_.insert(mentions_.end(), found.begin(), found.end());
  }

  const std::string quoted_;  // for messages
  const Scene& scene_;
  Tokens tokens_;
  std::vector<Mention> mentions_;
};

// The question with every object reference (and its article) replaced by one '@' token.
struct Masked {
  Tokens tokens;
  std::vector<int> ids;  // in order, each once
};

Masked MaskMentions(const Tokens& tokens, const std::vector<Mention>& mentions) {
  Masked m;
  size_t next = 0;
  for (size_t i = 0; i < tokens.size();) {
    if (next < mentions.size() && mentions[next].begin == i) {
      // "the red mug" -> "@": patterns then read "lean* toward* @".
      if (!m.tokens.empty() && (m.tokens.back().w == "the" || m.tokens.back().w == "a" || m.tokens.back().w == "an"))
        m.tokens.pop_back();
      m.tokens.push_back({"@"});
      if (std::find(m.ids.begin(), m.ids.end(), mentions[next].id) == m.ids.end()) m.ids.push_back(mentions[next].id);
      i = mentions[next++].end;
    } else {
      m.tokens.push_back(tokens[i++]);
    }
  }
  return m;
}

// Where a phrase first occurs in the masked question: words separated by
// spaces, a trailing '*' matches any word with that prefix, '@' an object.
std::optional<size_t> Find(const Tokens& t, std::string_view phrase) {
  std::vector<std::string> words;
  for (size_t start = 0; start < phrase.size();) {
    const size_t end = std::min(phrase.find(' ', start), phrase.size());
    words.emplace_back(phrase.substr(start, end - start));
    start = end + 1;
  }
  const auto matches = [](const std::string& token, const std::string& word) {
    if (word.ends_with('*')) return token.starts_with(std::string_view(word).substr(0, word.size() - 1));
    return token == word;
  };
  for (size_t i = 0; i + words.size() <= t.size(); ++i) {
    bool all = true;
    for (size_t k = 0; all && k < words.size(); ++k) all = matches(t[i + k].w, words[k]);
    if (all) return i;
  }
  return std::nullopt;
}

std::optional<size_t> FindAny(const Tokens& t, const std::vector<const char*>& phrases) {
  std::optional<size_t> first;
  for (const char* p : phrases)
    if (const auto at = Find(t, p); at && (!first || *at < *first)) first = at;
  return first;
}
bool HasAny(const Tokens& t, const std::vector<const char*>& phrases) { return FindAny(t, phrases).has_value(); }

// A relation between two objects, "A <holds> B" or "A <reverse> B".
struct Relation {
  const char* family;
  std::vector<const char*> holds, reverse;  // comparatives and superlatives
};

const std::vector<const char*> kTiltWords = {"tilt*", "inclin*", "lean*", "slant*"};

const std::vector<Relation>& Relations() {
  static const std::vector<Relation> list = {
      {"more_tilted",
       {"more tilted", "more inclined", "more slanted", "lean* more", "tilt* more", "inclin* more", "more lean*",
        "most tilted", "most inclined", "lean* most", "tilt* most", "most lean*"},
       {"straighter", "less tilted", "less inclined", "more upright", "more vertical", "lean* less", "tilt* less",
        "less lean*", "more straight", "most upright", "straightest", "least tilted", "least inclined"}},
      {"taller",
       {"taller", "tallest", "higher above the table", "reach* higher", "reach* further up", "reach* the highest"},
       {"shorter", "shortest", "lower above the table", "stay* lower", "reach* less high"}},
      {"above",
       {"above", "higher", "highest", "on top of", "positioned higher", "up higher"},
       {"below", "lower", "lowest", "beneath", "under", "underneath"}},
      {"left_of", {"left*"}, {"right*"}},
      {"behind",
       {"behind", "further back", "farther back", "furthest back", "farthest back", "farther away", "further away",
        "farther from the camera", "further from the camera", "more distant", "farthest", "furthest", "farther",
        "further", "most distant"},
       {"in front", "closer to the front", "nearer", "nearest", "closer", "closest", "in the front"}},
      {"bigger",
       {"bigger", "biggest", "larger", "largest", "more space", "most space", "more volume", "bulkier", "more bulky",
        "greater volume"},
       {"smaller", "smallest", "less bulky", "less space", "least space", "less volume", "tinier", "tiniest"}},
      {"wider", {"wider", "widest", "broader", "broadest"}, {"narrower", "narrowest", "thinner", "thinnest"}},
      {"deeper", {"deeper", "deepest"}, {"shallower", "shallowest"}},
  };
  return list;
}

// Which way a tilt or angle question points (axis and sign as in ParsedQuestion).
void ParseDirection(const Tokens& t, ParsedQuestion& q) {
  struct Word {
    std::vector<const char*> phrases;
    int axis, toward;
  };
  static const std::vector<Word> words = {
      {{"left", "leftward*"}, 0, -1},
      {{"right", "rightward*"}, 0, +1},
      {{"back", "backward*", "behind", "rear", "away from the camera"}, 1, +1},
      {{"front", "forward*", "toward* the camera", "toward* the viewer"}, 1, -1},
      {{"horizontal*", "sideways", "width axis", "w axis", "x axis", "along w", "about w", "along the width"}, 0, 0},
      {{"depth axis", "depth axes", "d axis", "y axis", "along d", "about d", "along the depth"}, 1, 0},
      {{"vertical*", "height axis", "h axis", "z axis", "along h"}, 2, 0},
  };
  std::optional<size_t> first;
  for (const auto& w : words)
    if (const auto at = FindAny(t, w.phrases); at && (!first || *at < *first)) {
      first = at;
      q.axis = w.axis;
      q.toward = w.toward;
    }
}

// The axis whose angle an angle_between question asks about.
int AngleAxis(const Tokens& t) {
  if (HasAny(t, {"horizontal ax*", "width ax*", "w ax*", "x ax*"})) return 0;
  if (HasAny(t, {"depth ax*", "d ax*", "y ax*"})) return 1;
  return 2;
}

bool IsUnitWord(const std::string& w) {
  static const std::set<std::string> words = {"degrees", "degree",      "radians",     "cm",     "centimeters",
                                              "centimetres", "meters",  "metres",      "m",      "mm",
                                              "millimeters", "millimetres", "inches"};
  return words.contains(w);
}

void ParseUnits(const Tokens& t, ParsedQuestion& q) {
  if (HasAny(t, {"in meters", "in metres", "in m", "many meters", "many metres"})) q.length_unit = "m";
  if (HasAny(t, {"in millimet*", "in mm", "many millimet*"})) q.length_unit = "mm";
  if (HasAny(t, {"in radians", "in rad", "many radians"})) q.angle_unit = "rad";
}

std::optional<QuestionForm> ParseForm(const Tokens& t, bool names_objects) {
  if (HasAny(t, {"which axis", "what axis", "which of the axes"})) return QuestionForm::kAxis;
  static const std::set<std::string> yes_no = {"is",  "are", "does",  "do",   "did",  "can",    "could", "would",
                                               "will", "has", "have", "was", "were", "whether", "if"};
  static const std::set<std::string> number = {"how",   "measure", "calculate", "determine", "compute", "estimate",
                                               "find",  "give",    "compare",   "report",    "what",    "whats"};
  for (size_t i = 0; i < t.size(); ++i) {
    // The first word of the question or of a clause ("From the camera's viewpoint, is ...").
    if (i > 0 && t[i - 1].w != "," && t[i - 1].w != ";" && t[i - 1].w != ":" && !(t[i].w == "whether" || t[i].w == "if"))
      continue;
    const std::string& w = t[i].w;
    const std::string next = i + 1 < t.size() ? t[i + 1].w : "";
    if (w == "how" && next == "many") {
      if (i + 2 < t.size() && IsUnitWord(t[i + 2].w)) return QuestionForm::kNumber;
      return QuestionForm::kCount;
    }
    if (w == "which" || (w == "what" && (next == "object" || next == "objects" || next == "item"))) {
      if (names_objects) return QuestionForm::kWhich;
      const bool plural = HasAny(t, {"objects", "object s", "items", "things", "are"});
      return plural ? QuestionForm::kList : QuestionForm::kWhich;
    }
    if (yes_no.contains(w)) return QuestionForm::kYesNo;
    if (number.contains(w)) return QuestionForm::kNumber;
  }
  return std::nullopt;
}

size_t ObjectsNeeded(const std::string& family) {
  static const std::set<std::string> one = {"is_tilted", "tilt_axis", "tilt_angle", "width_of", "depth_of", "height_of"};
  static const std::set<std::string> none = {"not_upright", "count_objects"};
  if (one.contains(family)) return 1;
  if (none.contains(family)) return 0;
  return 2;
}

// The words after "the"/"a" that no object matched: probably the unknown object.
std::string UnmatchedPhrases(const Tokens& masked) {
  static const std::set<std::string> stop = {
      "left",   "right",  "front",  "back",   "camera",     "table",   "viewer", "vertical", "horizontal",
      "axis",   "axes",   "ground", "image",  "picture",    "scene",   "other",  "same",     "distance",
      "angle",  "width",  "depth",  "height", "inclination", "tilt",   "most",   "objects",  "object",
      "top",    "bottom", "side",   "surface", "surfaces",  "edge",    "edges",  "space",    "relative",
      "camera's", "to",   "of",     "than",   "and",        "or",      "is",     "in",       "on",
      "vertically", "horizontally", "along", "from",        "with",    "s",      "first",  "second"};
  constexpr int kMaxListed = 5;  // a message, not a listing of the question
  std::string out;
  int listed = 0;
  for (size_t i = 0; i + 1 < masked.size(); ++i) {
    if (masked[i].w != "the" && masked[i].w != "a" && masked[i].w != "an") continue;
    std::string phrase;
    size_t k = i + 1;
    for (; k < masked.size() && masked[k].w != "@" && std::isalnum(masked[k].w[0]) && !stop.contains(masked[k].w); ++k)
      phrase += (phrase.empty() ? "" : " ") + masked[k].w;
    if (phrase.empty()) continue;
    if (++listed > kMaxListed) return out + ", ...";
    out += fmt::format("{}'{}'", out.empty() ? "" : ", ", Excerpt(phrase));
    i = k - 1;  // "the the the ...": one phrase, not one per word
  }
  return out;
}

ParsedQuestion NotTemplate(std::string why) {
  ParsedQuestion q;
  q.why_not = std::move(why);
  return q;
}

}  // namespace

std::vector<int> FindObjectMentions(const std::string& question, const Scene& scene) {
  MentionFinder finder(question, scene);
  return MaskMentions(finder.tokens(), finder.Find()).ids;
}

ParsedQuestion ParseQuestion(const std::string& question, const Scene& scene) {
  MentionFinder finder(question, scene);
  const Masked m = MaskMentions(finder.tokens(), finder.Find());
  const Tokens& t = m.tokens;
  const size_t k = m.ids.size();
  const auto form = ParseForm(t, k > 0);
  if (!form) return NotTemplate("no yes/no, which, how-many or measuring question recognised");

  ParsedQuestion q;
  q.form = *form;
  q.object_ids = m.ids;
  ParseUnits(t, q);
  const auto relation = [&](bool with_tilt_direction) {
    for (const Relation& r : Relations()) {
      const auto holds = FindAny(t, r.holds), reverse = FindAny(t, r.reverse);
      if (!holds && !reverse) continue;
      q.family = r.family;
      q.reverse = !holds || (reverse && *reverse < *holds);
      if (q.family == "more_tilted" && with_tilt_direction) ParseDirection(t, q);
      return true;
    }
    return false;
  };

  switch (q.form) {
    case QuestionForm::kYesNo: {
      const auto tilted = FindAny(t, {"tilt*", "inclin*", "lean*", "slant*", "not upright", "not straight",
                                      "not vertical", "crooked", "askew"});
      const auto upright = FindAny(t, {"upright", "straight", "vertical", "standing straight"});
      const Relation& more_tilted = Relations().front();
      if (HasAny(t, {"lean* toward* @", "lean* to @", "lean* in the direction of @", "tilt* toward* @",
                     "inclin* toward* @", "tilt* in the direction of @", "lean* at @"})) {
        q.family = "leaning_toward";
      } else if (k <= 1 && (tilted || upright) && !HasAny(t, more_tilted.holds) && !HasAny(t, more_tilted.reverse)) {
        q.family = "is_tilted";
        q.reverse = !tilted || (upright && *upright < *tilted);
        ParseDirection(t, q);
        if (q.toward == 0) q.axis = 2;  // only a side counts as a direction: "tilted to the left"
      } else {
        relation(true);
      }
      break;
    }
    case QuestionForm::kWhich:
      if (k == 1 && HasAny(t, {"closest", "nearest", "farthest", "furthest"})) {
        q.family = "closest_to";
        q.reverse = HasAny(t, {"farthest", "furthest"});
      } else {
        relation(true);
      }
      break;
    case QuestionForm::kNumber:
      if (HasAny(t, {"angle between", "relative angle", "angular deviation", "angular difference", "angle of @ and @",
                     "angle formed"})) {
        q.family = "angle_between";
        q.axis = AngleAxis(t);
      } else if (HasAny(t, {"tilt difference", "inclination difference", "difference in tilt",
                            "difference in inclination", "difference between the tilt*", "compare the angle* of tilt",
                            "compare the tilt*", "compare the inclination*"}) ||
                 (HasAny(t, kTiltWords) && HasAny(t, {"compared to", "compared with", "relative to @"}))) {
        q.family = "tilt_difference";
        ParseDirection(t, q);
      } else if (HasAny(t, {"surface*", "gap", "clearance", "closest point*", "nearest point*", "edge to edge",
                            "space between", "between the edges", "free space"})) {
        q.family = "gap";
      } else if (HasAny(t, {"distance", "how far", "apart", "far from", "far away from"})) {
        q.family = "distance";
      } else if (HasAny(t, kTiltWords) || HasAny(t, {"angle", "degrees", "radians"})) {
        q.family = "tilt_angle";
        ParseDirection(t, q);
      } else if (HasAny(t, {"wide", "width", "broad", "breadth"})) {
        q.family = "width_of";
      } else if (HasAny(t, {"deep", "depth"})) {
        q.family = "depth_of";
      } else if (HasAny(t, {"tall", "height", "high"})) {
        q.family = "height_of";
      }
      break;
    case QuestionForm::kCount:
    case QuestionForm::kList:
      if (k > 0) break;  // "How many objects are left of the mug?": not a template
      if ((HasAny(t, kTiltWords) || HasAny(t, {"not upright", "not standing", "not straight", "upright"}))) {
        q.family = "not_upright";
        q.reverse = !HasAny(t, kTiltWords) && !HasAny(t, {"not upright", "not standing", "not straight"});
      } else if (q.form == QuestionForm::kCount) {
        // "How many objects": all of them; "How many mugs": those whose head noun is the singular.
        for (const auto& tok : t) {
          for (const auto& o : scene.objects) {
            const Tokens name = Tokenize(o.name);
            if (!name.empty() && (tok.w == name.back().w + "s" || tok.w == name.back().w + "es"))
              q.object_ids.push_back(o.id);
          }
        }
        if (!q.object_ids.empty() || HasAny(t, {"object*", "item*", "thing*"})) q.family = "count_objects";
      }
      break;
    case QuestionForm::kAxis:
      if (k == 1 && HasAny(t, kTiltWords)) q.family = "tilt_axis";
      break;
  }
  if (q.family.empty()) return NotTemplate("no template matches the question's wording");

  const size_t needed = ObjectsNeeded(q.family);
  const bool any_count = q.form == QuestionForm::kWhich || q.family == "count_objects";
  const bool enough = any_count ? (k == 0 || k >= 2 || q.family == "closest_to") : k == needed;
  if (!enough) {
    // Too few objects and no phrase that could be the missing one: the question is about something else.
    const std::string unmatched = UnmatchedPhrases(t);
    if (k < needed && unmatched.empty())
      return NotTemplate(fmt::format("a {} question names {} objects; none found", q.family, needed));
    throw Error(fmt::format("question '{}': a {} question names {} object{}, found {}{}; objects in the scene: {}",
                            Excerpt(question, 200), q.family, needed, needed == 1 ? "" : "s", k,
                            unmatched.empty() ? "" : " (not recognised: " + unmatched + ")", SceneObjectList(scene)));
  }
  return q;
}

}  // namespace spatialpin

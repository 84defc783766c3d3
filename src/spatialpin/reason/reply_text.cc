#include "spatialpin/reason/reply_text.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "spatialpin/util/bounded_text.h"
#include "spatialpin/util/error.h"

namespace spatialpin::reply {

namespace {

constexpr std::size_t kMaxQuotedReply = 600;

void EraseAll(std::string& s, std::string_view what) {
  for (std::size_t p; (p = s.find(what)) != std::string::npos;) s.erase(p, what.size());
}

}  // namespace

[[noreturn]] void Fail(std::string_view stage, const std::string& problem, std::string_view reply) {
  // Cut at a character boundary: the message may end up in JSON.
  throw ReplyError(fmt::format("VLM stage '{}': {}; reply: \"{}\"", stage, problem, Excerpt(reply, kMaxQuotedReply)),
                   problem);
}

void CheckBounds(std::string_view stage, std::string_view reply) {
  if (const auto problem = TextBoundsProblem(reply, kMaxReplyBytes)) Fail(stage, "the reply " + *problem, reply);
}

std::string Trim(std::string_view s, std::string_view chars) {
  const std::size_t b = s.find_first_not_of(chars);
  if (b == std::string_view::npos) return "";
  const std::size_t e = s.find_last_not_of(chars);
  return std::string(s.substr(b, e - b + 1));
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string CleanLine(std::string line) {
  if (Trim(line).rfind("```", 0) == 0) return "";
  for (std::string_view mark : {"**", "__", "`", "*"}) EraseAll(line, mark);
  static const std::vector<std::string> kPrefixes = {"-", "+", ">", "#", "\u2022", "\u2013", "\u2014"};
  for (bool stripped = true; stripped;) {
    line = Trim(line);
    stripped = false;
    for (const std::string& p : kPrefixes) {
      // "-5 cm" is a number, not a bullet.
      if (line.rfind(p, 0) == 0 && !(line.size() > p.size() && std::isdigit(static_cast<unsigned char>(line[p.size()])))) {
        line.erase(0, p.size());
        stripped = true;
      }
    }
  }
  return line;
}

std::vector<std::string> CleanLines(std::string_view reply) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= reply.size()) {
    std::size_t end = reply.find('\n', start);
    if (end == std::string_view::npos) end = reply.size();
    lines.push_back(CleanLine(std::string(reply.substr(start, end - start))));
    start = end + 1;
  }
  return lines;
}

bool IsRefusal(const std::string& text) {
  static const std::regex kRefusal(
      R"(^(i(?:'|’)?m sorry|i am sorry|sorry,|i can(?:'|’)?t|i cannot|i(?:'|’)?m unable|i am unable|i(?:'|’)?m not able|as an ai))", kIcase);
  return std::regex_search(text, kRefusal);
}

std::optional<std::pair<std::string, std::string>> Labelled(const std::string& line, const std::regex& labels) {
  std::smatch m;
  if (!std::regex_match(line, m, labels)) return std::nullopt;
  return std::make_pair(Lower(m[1].str()), Trim(m[2].str()));
}

std::optional<std::string> LastLabelled(const std::vector<std::string>& lines, const std::regex& labels,
                                        const std::regex& want) {
  std::optional<std::string> found;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto l = Labelled(lines[i], labels);
    if (!l || !std::regex_search(l->first, want)) continue;
    std::string text = l->second;
    for (std::size_t j = i + 1; text.empty() && j < lines.size(); ++j)
      if (!Labelled(lines[j], labels)) text = lines[j];
      else break;
    found = text;
  }
  return found;
}

std::string JoinNonEmpty(const std::vector<std::string>& lines, std::string_view sep) {
  std::string out;
  for (const std::string& l : lines) {
    if (l.empty()) continue;
    if (!out.empty()) out += sep;
    out += l;
  }
  return out;
}

}  // namespace spatialpin::reply

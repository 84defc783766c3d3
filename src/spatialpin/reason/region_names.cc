#include "spatialpin/reason/region_names.h"

#include <regex>

#include <fmt/format.h>

#include "spatialpin/reason/reply_text.h"

namespace spatialpin {

std::vector<std::string> ParseRegionNamesReply(std::string_view reply, int count) {
  static const std::regex kLine(R"(^(?:region|object|obj|#)?\s*#?\s*(\d+)\s*[:=\-–)]\s*(.+)$)", std::regex::icase);
  std::vector<std::string> names(std::max(0, count));
  std::vector<bool> named(names.size(), false);
  int lines = 0;
  for (const std::string& line : reply::CleanLines(reply)) {
    std::smatch m;
    if (!std::regex_match(line, m, kLine)) continue;
    const int n = std::stoi(m[1].str().substr(0, 6));
    if (n < 0 || n >= count)
      reply::Fail("regions", fmt::format("region {} does not exist (numbers 0 to {})", n, count - 1), reply);
    if (named[n]) reply::Fail("regions", fmt::format("region {} is named twice", n), reply);
    std::string name = reply::Trim(m[2].str(), " \t.\"'");
    named[n] = true;
    ++lines;
    if (reply::Lower(name) != "unknown") names[n] = name;
  }
  if (lines == 0 && count > 0) reply::Fail("regions", "no line names a region (\"Region <n>: <name>\")", reply);
  for (int n = 0; n < count; ++n)
    if (names[n].empty()) names[n] = fmt::format("object {}", n);
  return names;
}

}  // namespace spatialpin

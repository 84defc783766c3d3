#pragma once

// Text handling shared by the parsers of VLM replies: models wrap the lines
// a prompt asks for in markdown, bullets and prose, so every parser first
// cleans lines and finds labelled fields the same way.

#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "spatialpin/util/error.h"

namespace spatialpin::reply {

// A reply a stage's parser cannot read. what() is "VLM stage '<stage>':
// <problem>; reply: "<first 600 characters>""; problem() alone is what the
// model is told when it is asked again.
class ReplyError : public Error {
 public:
  ReplyError(const std::string& message, std::string problem) : Error(message), problem_(std::move(problem)) {}
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

// Throws ReplyError.
[[noreturn]] void Fail(std::string_view stage, const std::string& problem, std::string_view reply);

// Fails unless the reply is within the caps of util/bounded_text.h (the
// parsers' regexes recurse per character: an unbounded line overflows the stack).
void CheckBounds(std::string_view stage, std::string_view reply);

// Case-insensitive ECMAScript, the flags of every reply pattern.
inline constexpr auto kIcase = std::regex::icase | std::regex::ECMAScript;

std::string Trim(std::string_view s, std::string_view chars = " \t\r\n");
std::string Lower(std::string s);

// One line without markdown emphasis, inline code marks, heading marks,
// bullets or quote marks; "" for a code-fence line.
std::string CleanLine(std::string line);
// The reply's lines, each cleaned.
std::vector<std::string> CleanLines(std::string_view reply);

// "I'm sorry, ...", "I cannot ...", "As an AI ...".
bool IsRefusal(const std::string& text);

// "Label: text" -> (lowercase label, trimmed text) when `labels` (two groups:
// label, text) matches the whole line.
std::optional<std::pair<std::string, std::string>> Labelled(const std::string& line, const std::regex& labels);

// The text of the last line whose label matches `want`, or the next
// non-empty unlabelled line when the label stands alone ("Conclusion:" then
// "horizontal").
std::optional<std::string> LastLabelled(const std::vector<std::string>& lines, const std::regex& labels,
                                        const std::regex& want);

std::string JoinNonEmpty(const std::vector<std::string>& lines, std::string_view sep);

}  // namespace spatialpin::reply

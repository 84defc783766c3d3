#pragma once

// Caps and checked conversions for untrusted text (motion plans, questions,
// VLM replies, request bodies) before it reaches a parser. libstdc++'s
// std::regex recurses about once per character it matches, so a line of some
// tens of kilobytes overflows the stack (measured: 32 KB crashes a 8 MB stack,
// with or without ASan); every regex input is kept far below that.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace spatialpin {

inline constexpr std::size_t kMaxTextLineBytes = 4096;      // one line of a plan or reply
inline constexpr std::size_t kMaxReplyBytes = 1 << 20;      // one VLM reply
inline constexpr std::size_t kMaxPlanBytes = 1 << 20;       // one motion plan
inline constexpr std::size_t kMaxQuestionBytes = 2000;      // one question

// "is 300000 bytes long (limit 1048576)" / "line 3 is 50000 bytes long (limit
// 4096)" when `text` breaks a cap, else nothing.
std::optional<std::string> TextBoundsProblem(std::string_view text, std::size_t max_bytes,
                                             std::size_t max_line_bytes = kMaxTextLineBytes);

// "byte 5 (0xff) is not UTF-8" for text that is not valid UTF-8 (overlong
// forms and surrogates included), else nothing. JSON output cannot hold such
// text: it must be refused where it enters.
std::optional<std::string> Utf8Problem(std::string_view text);

// At most `max_bytes` of `text` for an error message, cut at a UTF-8
// character boundary, with "... (N more bytes)" when cut.
std::string Excerpt(std::string_view text, std::size_t max_bytes = 80);

// std::stoi / std::stod that throw spatialpin::Error "<what>: '<text>' is not
// a number in range" instead of std::out_of_range / std::invalid_argument.
int ToInt(const std::string& text, std::string_view what);
double ToDouble(const std::string& text, std::string_view what);

}  // namespace spatialpin

#include "spatialpin/util/bounded_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

std::optional<std::string> TextBoundsProblem(std::string_view text, std::size_t max_bytes,
                                             std::size_t max_line_bytes) {
  if (text.size() > max_bytes) return fmt::format("is {} bytes long (limit {})", text.size(), max_bytes);
  std::size_t line = 1;
  for (std::size_t start = 0; start <= text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    if (end - start > max_line_bytes)
      return fmt::format("line {} is {} bytes long (limit {})", line, end - start, max_line_bytes);
    start = end + 1;
  }
  return std::nullopt;
}

std::optional<std::string> Utf8Problem(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = s[i];
    std::size_t n = 0;
    unsigned min = 0, cp = 0;
    if (c < 0x80) n = 1;
    else if ((c & 0xE0) == 0xC0) n = 2, min = 0x80, cp = c & 0x1F;
    else if ((c & 0xF0) == 0xE0) n = 3, min = 0x800, cp = c & 0x0F;
    else if ((c & 0xF8) == 0xF0) n = 4, min = 0x10000, cp = c & 0x07;
    bool ok = n > 0 && i + n <= text.size();
    for (std::size_t k = 1; ok && k < n; ++k) {
      ok = (s[i + k] & 0xC0) == 0x80;
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    if (ok && n > 1) ok = cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (!ok) return fmt::format("byte {} (0x{:02x}) is not UTF-8", i + 1, c);
    i += n;
  }
  return std::nullopt;
}

std::string Excerpt(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  return fmt::format("{}... ({} more bytes)", text.substr(0, cut), text.size() - cut);
}

int ToInt(const std::string& text, std::string_view what) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || errno == ERANGE || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max())
    throw Error(fmt::format("{}: '{}' is not a number in range", what, Excerpt(text, 40)));
  return static_cast<int>(v);
}

double ToDouble(const std::string& text, std::string_view what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  // Underflow to a tiny value is harmless; overflow and no digits are not.
  if (end == text.c_str() || !std::isfinite(v) || (errno == ERANGE && std::abs(v) > 1))
    throw Error(fmt::format("{}: '{}' is not a number in range", what, Excerpt(text, 40)));
  return v;
}

}  // namespace spatialpin

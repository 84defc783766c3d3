#include "spatialpin/models/backends/unicode_tables.h"

#include <algorithm>
#include <cstdint>
#include <iterator>

namespace spatialpin::unicode {
namespace {

struct CodeRange {
  char32_t first;
  char32_t last;
};
struct LowerMapping {
  char32_t from;
  char32_t to;
};
struct LowerExpansion {
  char32_t from;
  char32_t to[3];  // unused trailing slots are 0
};

#include "spatialpin/models/backends/unicode_data.inc"

template <std::size_t N>
bool InRanges(const CodeRange (&ranges)[N], char32_t c) {
  const auto* it = std::upper_bound(std::begin(ranges), std::end(ranges), c,
                                    [](char32_t v, const CodeRange& r) { return v < r.first; });
  return it != std::begin(ranges) && c <= std::prev(it)->last;
}

bool IsCased(char32_t c) { return InRanges(kCasedRanges, c); }
bool IsCaseIgnorable(char32_t c) { return InRanges(kCaseIgnorableRanges, c); }

constexpr char32_t kCapitalSigma = 0x3A3;
constexpr char32_t kFinalSigma = 0x3C2;
constexpr char32_t kReplacement = 0xFFFD;

bool FinalSigmaAt(std::u32string_view text, std::size_t i) {
  std::size_t j = i;
  while (j > 0 && IsCaseIgnorable(text[j - 1])) --j;
  if (j == 0 || !IsCased(text[j - 1])) return false;
  std::size_t k = i + 1;
  while (k < text.size() && IsCaseIgnorable(text[k])) ++k;
  return k == text.size() || !IsCased(text[k]);
}

}  // namespace

bool IsLetter(char32_t c) { return InRanges(kLetterRanges, c); }
bool IsNumber(char32_t c) { return InRanges(kNumberRanges, c); }
bool IsSpace(char32_t c) { return InRanges(kSpaceRanges, c); }
bool IsStrippedSpace(char32_t c) { return IsSpace(c) || (c >= 0x1C && c <= 0x1F); }

std::u32string DecodeUtf8(std::string_view bytes) {
  std::u32string out;
  out.reserve(bytes.size());
  std::size_t i = 0;
  while (i < bytes.size()) {
    const auto b0 = static_cast<uint8_t>(bytes[i]);
    if (b0 < 0x80) {
      out.push_back(b0);
      ++i;
      continue;
    }
    // Length and the allowed range of the second byte (which excludes overlong forms,
    // surrogates and code points above U+10FFFF) by the lead byte.
    int length = 0;
    uint8_t lo = 0x80, hi = 0xBF;
    char32_t c = 0;
    if (b0 >= 0xC2 && b0 <= 0xDF) {
      length = 2, c = b0 & 0x1F;
    } else if (b0 >= 0xE0 && b0 <= 0xEF) {
      length = 3, c = b0 & 0x0F;
      if (b0 == 0xE0) lo = 0xA0;
      if (b0 == 0xED) hi = 0x9F;
    } else if (b0 >= 0xF0 && b0 <= 0xF4) {
      length = 4, c = b0 & 0x07;
      if (b0 == 0xF0) lo = 0x90;
      if (b0 == 0xF4) hi = 0x8F;
    }
    std::size_t used = 1;
    bool ok = length > 0;
    for (int k = 1; ok && k < length; ++k) {
      if (i + k >= bytes.size()) {
        ok = false;
        break;
      }
      const auto b = static_cast<uint8_t>(bytes[i + k]);
      const uint8_t kl = k == 1 ? lo : 0x80, kh = k == 1 ? hi : 0xBF;
      if (b < kl || b > kh) {
        ok = false;
        break;
      }
      c = (c << 6) | (b & 0x3F);
      ++used;
    }
    out.push_back(ok ? c : kReplacement);
    i += used;
  }
  return out;
}

void AppendUtf8(char32_t c, std::string& out) {
  if (c < 0x80) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (c >> 6)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (c >> 12)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (c >> 18)));
    out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

std::u32string ToLower(std::u32string_view text) {
  std::u32string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char32_t c = text[i];
    if (c == kCapitalSigma && FinalSigmaAt(text, i)) {
      out.push_back(kFinalSigma);
      continue;
    }
    const auto* single = std::lower_bound(std::begin(kLowerSingle), std::end(kLowerSingle), c,
                                          [](const LowerMapping& m, char32_t v) { return m.from < v; });
    if (single != std::end(kLowerSingle) && single->from == c) {
      out.push_back(single->to);
      continue;
    }
    const auto* multi = std::find_if(std::begin(kLowerMulti), std::end(kLowerMulti),
                                     [c](const LowerExpansion& m) { return m.from == c; });
    if (multi != std::end(kLowerMulti)) {
      for (char32_t t : multi->to) {
        if (t != 0) out.push_back(t);
      }
      continue;
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace spatialpin::unicode

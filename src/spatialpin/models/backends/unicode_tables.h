#pragma once

#include <string>
#include <string_view>

// The few Unicode facts the CLIP tokenizer needs, taken from Python's unicodedata by
// scripts/make_unicode_tables.py, so text is classified and lower-cased as CLIP's Python does.
namespace spatialpin::unicode {

bool IsLetter(char32_t c);         // \p{L}
bool IsNumber(char32_t c);         // \p{N}
bool IsSpace(char32_t c);          // \s of Python's regex module (Unicode White_Space)
bool IsStrippedSpace(char32_t c);  // str.strip()'s whitespace: IsSpace and U+001C..U+001F

// Decodes UTF-8; each maximal ill-formed subsequence becomes one U+FFFD, as Python's
// bytes.decode("utf-8", errors="replace") does.
std::u32string DecodeUtf8(std::string_view bytes);
void AppendUtf8(char32_t c, std::string& out);

// Python's str.lower(): full lower-case mappings, and a capital sigma becomes final (U+03C2)
// after a cased letter when no cased letter follows (case-ignorable ones skipped both ways).
std::u32string ToLower(std::u32string_view text);

}  // namespace spatialpin::unicode

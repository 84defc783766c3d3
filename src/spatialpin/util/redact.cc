#include "spatialpin/util/redact.h"

#include <array>
#include <cctype>
#include <optional>
#include <string_view>
#include <vector>

namespace spatialpin {
namespace {

constexpr std::string_view kRedacted = "[redacted]";

std::optional<int> HexValue(std::string_view s) {
  int v = 0;
  for (const char c : s) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return std::nullopt;
    v = v * 16 + (std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : std::tolower(c) - 'a' + 10);
  }
  return v;
}

// How many bytes of `text` from `at` spell the character `c`: literally, as
// \uXXXX, \/ or %XX; 0 when they do not.
std::size_t EncodedLength(std::string_view text, std::size_t at, unsigned char c) {
  const std::string_view rest = text.substr(at);
  if (!rest.empty() && static_cast<unsigned char>(rest[0]) == c) return 1;
  if (rest.size() >= 6 && rest[0] == '\\' && rest[1] == 'u' && HexValue(rest.substr(2, 4)) == c) return 6;
  if (rest.size() >= 2 && rest[0] == '\\' && rest[1] == '/' && c == '/') return 2;
  if (rest.size() >= 3 && rest[0] == '%' && HexValue(rest.substr(1, 2)) == c) return 3;
  if (!rest.empty() && rest[0] == '+' && c == ' ') return 1;  // form encoding
  return 0;
}

// Replaces every span of `text` that spells `secret` character by character.
std::string RedactSpelled(const std::string& text, const std::string& secret) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t at = i, k = 0;
    for (; k < secret.size(); ++k) {
      const std::size_t n = EncodedLength(text, at, static_cast<unsigned char>(secret[k]));
      if (n == 0) break;
      at += n;
    }
    if (k == secret.size()) {
      out += kRedacted;
      i = at;
    } else {
      out += text[i++];
    }
  }
  return out;
}

std::string Base64(std::string_view bytes, bool url_safe) {
  static constexpr char kStd[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  static constexpr char kUrl[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  const char* alphabet = url_safe ? kUrl : kStd;
  std::string out;
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += alphabet[(v >> s) & 63];
  }
  return out;  // the trailing partial group depends on what follows: left out
}

// The base64 characters that encode `secret` whatever precedes it: encoded at
// offset 0, 1 or 2 within a 3-byte group, dropping the characters that mix
// in unknown neighbouring bytes.
std::vector<std::string> Base64Cores(const std::string& secret) {
  std::vector<std::string> cores;
  for (const bool url_safe : {false, true}) {
    for (std::size_t pad = 0; pad < 3; ++pad) {
      const std::string padded = std::string(pad, '\0') + secret;
      std::string encoded = Base64(padded, url_safe);
      const std::size_t skip = pad == 0 ? 0 : pad + 1;  // characters touched by the padding
      if (encoded.size() <= skip + 4) continue;          // too short to be telling
      cores.push_back(encoded.substr(skip));
    }
  }
  return cores;
}

std::string RedactLiteral(std::string text, const std::string& needle) {
  for (auto pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + kRedacted.size()))
    text.replace(pos, needle.size(), kRedacted);
  return text;
}

}  // namespace

std::string RedactEncodedSecret(std::string text, const std::string& secret) {
  if (secret.empty()) return text;
  text = RedactSpelled(text, secret);
  if (secret.size() >= 6)
    for (const std::string& core : Base64Cores(secret)) text = RedactLiteral(std::move(text), core);
  return text;
}

}  // namespace spatialpin

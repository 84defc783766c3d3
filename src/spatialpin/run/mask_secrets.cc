#include "spatialpin/run/mask_secrets.h"

#include <algorithm>
#include <cctype>
#include <regex>
#include <string>

namespace spatialpin {
namespace {

bool NamesSecret(std::string key) {
  std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* word : {"key", "token", "password", "secret"})
    if (key.find(word) != std::string::npos) return true;
  return false;
}

std::string MaskUrlCredentials(const std::string& s) {
  static const std::regex userinfo(R"(([A-Za-z][A-Za-z0-9+.-]*://)[^/@\s]+@)");
  return std::regex_replace(s, userinfo, "$1***@");
}

}  // namespace

nlohmann::json MaskSecrets(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : j.items()) out[key] = NamesSecret(key) ? nlohmann::json("***") : MaskSecrets(value);
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : j) out.push_back(MaskSecrets(v));
    return out;
  }
  if (j.is_string()) return MaskUrlCredentials(j.get<std::string>());
  return j;
}

}  // namespace spatialpin

#pragma once

#include <nlohmann/json.hpp>

namespace spatialpin {

// A copy of `j` fit to print: every value under a key that names a secret
// (containing "key", "token", "password" or "secret", any case) becomes
// "***", and a URL's user:password@ part "***@", at any depth.
nlohmann::json MaskSecrets(const nlohmann::json& j);

}  // namespace spatialpin

#pragma once

// Removing a secret from text that may hold it encoded: a server that echoes
// the key JSON-escaped ("\u0073\u006b..."), URL-encoded ("%73k-...") or in
// base64 must not get it into a log, cassette or error once decoded.

#include <string>

namespace spatialpin {

// `text` with every occurrence of `secret` replaced by "[redacted]": literal,
// with any of its characters written as a JSON \uXXXX escape, "\/" or a URL
// %XX escape, and its standard or URL-safe base64 encoding (at each of the
// three alignments, so also inside a longer base64 string).
std::string RedactEncodedSecret(std::string text, const std::string& secret);

}  // namespace spatialpin

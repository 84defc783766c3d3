#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spatialpin/models/model_options.h"

namespace spatialpin {

struct HttpRequest {
  std::string method = "GET";     // "GET" or "POST"
  std::string url;
  std::vector<std::string> headers;  // "Name: value"
  std::string body;                  // sent with POST
  // Never printed: removed from every message, including echoed reply bodies.
  std::string secret;
};

struct HttpResponse {
  long status = 0;
  std::string body;
};

// Sends `request` over libcurl. Connection errors, timeouts, 429 and 5xx are
// retried with exponential backoff and seeded jitter, honouring Retry-After
// (seconds), every delay capped at max_backoff_s; other statuses throw at once.
// Returns a 2xx response. Errors are spatialpin::Error "`what`: problem", the
// problem being the last status with a body excerpt, or the libcurl failure,
// and how many attempts were made.
HttpResponse SendWithRetries(const HttpRequest& request, const HttpRetryOptions& options, const std::string& what);

// `url` with any user:password@ and ?query removed, safe to print.
std::string RedactUrl(const std::string& url);

// `text` with every occurrence of `secret` replaced by "[redacted]", also
// JSON-escaped, URL-encoded or in base64 (util/redact.h).
std::string RedactSecret(std::string text, const std::string& secret);

// The first 200 characters of a reply body on one line, for messages.
std::string BodyExcerpt(const std::string& body);

}  // namespace spatialpin

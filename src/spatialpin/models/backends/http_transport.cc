#include "spatialpin/models/backends/http_transport.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include <curl/curl.h>
#include <fmt/format.h>

#include "spatialpin/util/error.h"
#include "spatialpin/util/redact.h"

namespace spatialpin {
namespace {

struct BodySink {
  std::string* body;
  std::size_t max_bytes;
  bool too_long = false;
};

// Stops the transfer (CURLE_WRITE_ERROR) once the body passes its cap, so a
// hostile server cannot make us hold gigabytes.
size_t AppendBody(char* data, size_t size, size_t n, void* out) {
  auto* sink = static_cast<BodySink*>(out);
  if (sink->body->size() + size * n > sink->max_bytes) {
    sink->too_long = true;
    return 0;
  }
  sink->body->append(data, size * n);
  return size * n;
}

// A longer reply body is an error, not held in memory (a 1.5 GB body once took 7.8 GB).
constexpr std::size_t kMaxBodyBytes = 64u << 20;

// libcurl reads 0 ms as "no timeout": a positive timeout never rounds to it.
long Milliseconds(double seconds) { return std::max(1L, static_cast<long>(std::ceil(seconds * 1000))); }

// Captures Retry-After (delta-seconds form; HTTP dates are ignored).
size_t ReadHeader(char* data, size_t size, size_t n, void* out) {
  std::string line(data, size * n);
  std::string lower = line;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.rfind("retry-after:", 0) == 0) {
    char* end = nullptr;
    const double s = std::strtod(line.c_str() + 12, &end);
    if (end != line.c_str() + 12 && s >= 0) *static_cast<double*>(out) = s;
  }
  return size * n;
}

bool RetryableStatus(long status) { return status == 429 || status >= 500; }

bool RetryableCurlError(CURLcode rc) {
  return rc == CURLE_OPERATION_TIMEDOUT || rc == CURLE_COULDNT_CONNECT || rc == CURLE_COULDNT_RESOLVE_HOST ||
         rc == CURLE_GOT_NOTHING || rc == CURLE_SEND_ERROR || rc == CURLE_RECV_ERROR;
}

}  // namespace

std::string RedactUrl(const std::string& url) {
  std::string u = url.substr(0, url.find('?'));
  const auto scheme = u.find("://");
  const auto host_start = scheme == std::string::npos ? 0 : scheme + 3;
  const auto at = u.find('@', host_start);
  const auto slash = u.find('/', host_start);
  if (at != std::string::npos && (slash == std::string::npos || at < slash)) u.erase(host_start, at + 1 - host_start);
  return u;
}

std::string RedactSecret(std::string text, const std::string& secret) { return RedactEncodedSecret(std::move(text), secret); }

std::string BodyExcerpt(const std::string& body) {
  std::string s = body.substr(0, 200);
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

HttpResponse SendWithRetries(const HttpRequest& request, const HttpRetryOptions& options, const std::string& what) {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  const auto fail = [&](const std::string& problem) {
    return Error(RedactSecret(fmt::format("{}: {}", what, problem), request.secret));
  };
  if (options.max_attempts < 1) throw fail("max_attempts must be at least 1");
  if (!(options.timeout_s > 0) || !(options.connect_timeout_s > 0)) throw fail("timeouts must be positive");
  // Anything else (file://, ftp://, ...) would let a configured URL read local files into a message.
  if (!request.url.starts_with("http://") && !request.url.starts_with("https://"))
    throw fail(fmt::format("only http:// and https:// URLs are allowed, not '{}'", RedactUrl(request.url)));
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> jitter(0.5, 1.0);
  std::string last_problem;
  for (int attempt = 1; attempt <= options.max_attempts; ++attempt) {
    std::unique_ptr<CURL, decltype(&curl_easy_cleanup)> curl(curl_easy_init(), &curl_easy_cleanup);
    if (!curl) throw fail("could not start libcurl");
    HttpResponse r;
    double retry_after = -1;
    curl_slist* headers = nullptr;
    for (const auto& h : request.headers) headers = curl_slist_append(headers, h.c_str());
    std::unique_ptr<curl_slist, decltype(&curl_slist_free_all)> header_guard(headers, &curl_slist_free_all);
    curl_easy_setopt(curl.get(), CURLOPT_URL, request.url.c_str());
    curl_easy_setopt(curl.get(), CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(curl.get(), CURLOPT_PROTOCOLS_STR, "http,https");
    curl_easy_setopt(curl.get(), CURLOPT_REDIR_PROTOCOLS_STR, "http,https");
    curl_easy_setopt(curl.get(), CURLOPT_TIMEOUT_MS, Milliseconds(options.timeout_s));
    curl_easy_setopt(curl.get(), CURLOPT_CONNECTTIMEOUT_MS, Milliseconds(options.connect_timeout_s));
    BodySink sink{&r.body, kMaxBodyBytes};
    curl_easy_setopt(curl.get(), CURLOPT_WRITEFUNCTION, AppendBody);
    curl_easy_setopt(curl.get(), CURLOPT_WRITEDATA, &sink);
    curl_easy_setopt(curl.get(), CURLOPT_HEADERFUNCTION, ReadHeader);
    curl_easy_setopt(curl.get(), CURLOPT_HEADERDATA, &retry_after);
    curl_easy_setopt(curl.get(), CURLOPT_HTTPHEADER, headers);
    if (request.method == "POST") {
      curl_easy_setopt(curl.get(), CURLOPT_POSTFIELDS, request.body.c_str());
      curl_easy_setopt(curl.get(), CURLOPT_POSTFIELDSIZE, long(request.body.size()));
    }
    const CURLcode rc = curl_easy_perform(curl.get());
    if (sink.too_long) throw fail(fmt::format("the reply body is over {} MB", kMaxBodyBytes >> 20));
    if (rc != CURLE_OK) {
      last_problem = rc == CURLE_OPERATION_TIMEDOUT ? fmt::format("timed out after {} s", options.timeout_s)
                                                    : fmt::format("connection failed ({})", curl_easy_strerror(rc));
      if (!RetryableCurlError(rc)) throw fail(last_problem);
    } else {
      curl_easy_getinfo(curl.get(), CURLINFO_RESPONSE_CODE, &r.status);
      if (r.status >= 200 && r.status < 300) return r;
      // Redacted before cutting, so no fragment of an echoed secret survives.
      last_problem = fmt::format("HTTP {}: \"{}\"", r.status, BodyExcerpt(RedactSecret(r.body, request.secret)));
      if (!RetryableStatus(r.status)) throw fail(last_problem);
    }
    if (attempt == options.max_attempts) break;
    double delay = options.backoff_s * std::pow(2.0, attempt - 1) * jitter(rng);
    if (retry_after >= 0) delay = std::max(delay, retry_after);
    delay = std::min(delay, options.max_backoff_s);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  }
  throw fail(fmt::format("{} (gave up after {} attempts)", last_problem, options.max_attempts));
}

}  // namespace spatialpin

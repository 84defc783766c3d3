#include "spatialpin/models/backend_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

namespace {

bool IsHttpUrl(const std::string& url) { return url.rfind("http://", 0) == 0 || url.rfind("https://", 0) == 0; }

}  // namespace

BackendSpec ParseBackendSpec(const std::string& spec, const std::string& what,
                             const std::vector<std::string>& plain_names) {
  BackendSpec b;
  const auto colon = spec.find(':');
  b.kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  auto fail = [&](const std::string& why) {
    return Error(fmt::format("{} \"{}\": {}", what, spec, why));
  };
  if (b.kind == "onnx" || b.kind == "torchscript") {
    if (rest.empty()) throw fail(fmt::format("expected {}:PATH to a model or its .json card", b.kind));
    b.path = rest;
  } else if (b.kind == "kserve") {
    const auto hash = rest.rfind('#');
    if (hash == std::string::npos || hash + 1 == rest.size())
      throw fail("expected kserve:URL#MODEL, e.g. kserve:http://127.0.0.1:8000#depth");
    b.url = rest.substr(0, hash);
    b.model = rest.substr(hash + 1);
    while (!b.url.empty() && b.url.back() == '/') b.url.pop_back();
    if (!IsHttpUrl(b.url)) throw fail("the URL must start with http:// or https://");
  } else if (b.kind == "http") {
    b.url = rest;
    if (!IsHttpUrl(b.url)) throw fail("expected http:URL with an http:// or https:// URL");
  } else if (b.kind == "fov") {
    char* end = nullptr;
    b.value = std::strtod(rest.c_str(), &end);
    if (rest.empty() || *end != '\0' || !(b.value > 0 && b.value < 180))
      throw fail("expected fov:DEGREES with 0 < DEGREES < 180");
  } else if (b.kind == "exif" && colon != std::string::npos) {
    char* end = nullptr;
    b.value = std::strtod(rest.c_str(), &end);
    if (rest.empty() || *end != '\0' || !(b.value > 0 && b.value < 1000))
      throw fail("expected exif:SENSOR_WIDTH_MM with a positive width in millimetres");
  } else if (colon != std::string::npos ||
             std::find(plain_names.begin(), plain_names.end(), b.kind) == plain_names.end()) {
    std::string names;
    for (const std::string& n : plain_names) names += n + ", ";
    throw fail(fmt::format("unknown backend (expected {}or a form such as onnx:PATH or kserve:URL#MODEL)", names));
  }
  return b;
}

}  // namespace spatialpin

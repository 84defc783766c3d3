#pragma once

#include <string>
#include <vector>

namespace spatialpin {

// A parsed backend choice: "sensor", "exif", "given" (kind only),
// "onnx:PATH" or "torchscript:PATH" (kind + path: the model or its .json card), "kserve:URL#MODEL" (kind + url + model),
// "fov:DEG" (kind + value), "exif:SENSOR_WIDTH_MM" (kind + value),
// "http:URL" (kind + url; the reconstructor service). Plain names are the
// option's own (box-depth, telea, depth-lift, ...).
struct BackendSpec {
  std::string kind;
  std::string path;   // onnx, torchscript
  std::string url;    // kserve base URL, e.g. http://127.0.0.1:8000; the http: endpoint
  std::string model;  // kserve model name
  double value = 0;   // fov
};

// Throws spatialpin::Error naming `what` (e.g. "--depth") and the spec when
// the kind is neither one of `plain_names` nor a NAME:VALUE form, or a path,
// URL or model name is missing.
BackendSpec ParseBackendSpec(const std::string& spec, const std::string& what,
                             const std::vector<std::string>& plain_names = {"sensor", "given", "exif"});

}  // namespace spatialpin

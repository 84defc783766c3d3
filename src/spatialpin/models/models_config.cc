#include "spatialpin/util/json_file.h"
#include "spatialpin/models/models_config.h"

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/models/backend_spec.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

std::string Resolve(const std::string& path, const std::filesystem::path& base_dir) {
  const std::filesystem::path p(path);
  return p.is_absolute() || base_dir.empty() ? path : (base_dir / p).string();
}

double Positive(const nlohmann::json& j, const char* key, double fallback, const std::string& what) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number() || !(j[key].get<double>() > 0))
    throw Error(fmt::format("{}: \"{}\" must be a positive number", what, key));
  return j[key].get<double>();
}

BackendChoice ParseChoice(const nlohmann::json& j, const std::filesystem::path& base_dir, const std::string& what,
                          const std::vector<std::string>& plain_names) {
  BackendChoice c;
  if (j.is_string()) {
    c.spec = j.get<std::string>();
  } else if (j.is_object() && j.contains("backend") && j["backend"].is_string()) {
    c.spec = j["backend"].get<std::string>();
    if (j.contains("card")) {
      if (!j["card"].is_string()) throw Error(what + ": \"card\" must be a path string");
      c.options.card_path = Resolve(j["card"].get<std::string>(), base_dir);
    }
    KServeOptions& k = c.options.kserve;
    k.timeout_s = Positive(j, "timeout_s", k.timeout_s, what);
    k.connect_timeout_s = Positive(j, "connect_timeout_s", k.connect_timeout_s, what);
    k.backoff_s = Positive(j, "backoff_s", k.backoff_s, what);
    if (j.contains("threads")) {
      if (!j["threads"].is_number_integer() || j["threads"].get<int>() < 1 || j["threads"].get<int>() > 256)
        throw Error(what + ": \"threads\" must be an integer in [1, 256]");
      c.options.threads = j["threads"].get<int>();
    }
    if (j.contains("max_attempts")) {
      if (!j["max_attempts"].is_number_integer() || j["max_attempts"].get<int>() < 1)
        throw Error(what + ": \"max_attempts\" must be an integer >= 1");
      k.max_attempts = j["max_attempts"].get<int>();
    }
  } else {
    throw Error(what + ": expected a backend spec string or an object with a \"backend\" string");
  }
  const BackendSpec b = ParseBackendSpec(c.spec, what, plain_names);  // fail at load, not at first use
  if (b.kind == "onnx" || b.kind == "torchscript") c.spec = b.kind + ":" + Resolve(b.path, base_dir);
  return c;
}

}  // namespace

ModelsConfig ModelsConfig::FromJson(const nlohmann::json& j, const std::filesystem::path& base_dir,
                                    const std::string& what) {
  if (!j.is_object()) throw Error(what + ": expected a JSON object");
  ModelsConfig c;
  struct Key {
    const char* name;
    std::vector<std::string> plain_names;
    BackendChoice* choice;
  };
  const Key keys[] = {{"depth", {"sensor"}, &c.depth},
                      {"intrinsics", {"given", "exif"}, &c.intrinsics},
                      {"segmenter", {"files", "rgbd", "box-depth", "grabcut"}, &c.segmenter},
                      {"inpainter", {"telea", "ns", "navier-stokes"}, &c.inpainter},
                      {"detector", {}, &c.detector},
                      {"reconstructor", {"auto", "file", "depth-lift"}, &c.reconstructor}};
  for (const auto& [key, value] : j.items()) {
    // Captured by name, not as the binding: clang 14 (the fuzz build) cannot capture structured bindings.
    const auto k = std::find_if(std::begin(keys), std::end(keys), [&name = key](const Key& x) { return name == x.name; });
    if (k == std::end(keys))
      throw Error(fmt::format("{}: unknown key \"{}\" (expected depth, intrinsics, segmenter, inpainter, detector or "
                              "reconstructor)",
                              what, key));
    *k->choice = ParseChoice(value, base_dir, fmt::format("{} \"{}\"", what, key), k->plain_names);
  }
  return c;
}

ModelsConfig ModelsConfig::Load(const std::filesystem::path& path) {
  const std::string what = "config " + path.string();
  return FromJson(ReadJsonFile(path, what), path.parent_path(), what);
}

}  // namespace spatialpin

#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "spatialpin/models/depth_estimator.h"

namespace spatialpin {

// One backend choice: a spec (as for --depth / --intrinsics) and its options.
struct BackendChoice {
  std::string spec;
  ModelOptions options;
};

// The perception-model section of a config file, e.g.
//   {"depth": "onnx:models/depth.onnx",
//    "intrinsics": {"backend": "kserve:http://127.0.0.1:8000#fov", "card": "fov.json",
//                   "timeout_s": 10, "max_attempts": 3, "backoff_s": 0.5},
//    "segmenter": "onnx:cards/sam_box.json", "detector": "kserve:http://127.0.0.1:8000#owlvit",
//    "inpainter": "kserve:http://127.0.0.1:8000#lama", "reconstructor": "http:http://127.0.0.1:9000/mesh"}
// Each entry is a spec string or an object with "backend" and optional
// "card", "timeout_s", "connect_timeout_s", "max_attempts", "backoff_s",
// "threads" (torchscript: LibTorch's thread count).
// Relative onnx: and torchscript: paths and cards are resolved against `base_dir`.
struct ModelsConfig {
  BackendChoice depth{"sensor", {}};
  BackendChoice intrinsics{"given", {}};
  BackendChoice segmenter{"files", {}};
  BackendChoice inpainter{"telea", {}};
  BackendChoice detector{"", {}};          // "": box prompts
  BackendChoice reconstructor{"auto", {}};  // its options.kserve are the HTTP timeouts and retries

  // Throws spatialpin::Error naming `what` and the bad key.
  static ModelsConfig FromJson(const nlohmann::json& j, const std::filesystem::path& base_dir, const std::string& what);
  static ModelsConfig Load(const std::filesystem::path& path);
};

}  // namespace spatialpin

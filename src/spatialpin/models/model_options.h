#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace spatialpin {

// The settings that choose and reach a backend, shared by the registry
// (registry.h) and the config file (models_config.h).

// Timeouts and the retry budget of one remote call.
struct HttpRetryOptions {
  double timeout_s = 30;          // whole request
  double connect_timeout_s = 5;
  int max_attempts = 4;           // first try included
  double backoff_s = 0.25;        // first retry's delay before jitter, doubling after
  double max_backoff_s = 8;       // also caps a server's Retry-After
  uint32_t seed = 0;              // jitter
};

// A KServe v2 server's timeouts and retries.
using KServeOptions = HttpRetryOptions;

// How a model backend is reached, beyond its spec.
struct ModelOptions {
  // An ONNX model's card is this when given, else the file beside the model
  // (CardPathFor); a KServe model's card is this when given, else its input
  // size comes from the server's metadata with the default output (metric
  // depth in metres, or vertical FOV in degrees).
  std::string card_path;
  KServeOptions kserve;  // timeouts and retries for kserve: specs
  int threads = 0;       // torchscript: LibTorch's intra-op threads (0: its default, one per core)
};

// How to reach a VLM. Empty strings fall back to the environment:
// SPATIALPIN_VLM_BASE_URL, SPATIALPIN_VLM_MODEL. The API key comes only from
// the environment: SPATIALPIN_VLM_API_KEY, else OPENAI_API_KEY.
struct VlmOptions {
  std::string base_url;              // "https://api.openai.com/v1", "http://localhost:11434/v1", ...
  std::string model;                 // also selects the model a replay hashes with
  std::optional<double> temperature;  // overrides every request's
  std::optional<int> max_tokens;      // overrides every request's
  // > 0: images shrunk to this longer side before sending (the paper sends
  // 640 x 480); 0: as they are.
  int max_image_side = 640;
  int reprompts = 2;  // a reply the stage cannot read is asked again this many times
  HttpRetryOptions http{.timeout_s = 120, .connect_timeout_s = 10};
  std::string record_dir;  // store every request and reply as a cassette here
  std::string replay_dir;  // answer from the cassettes here: no network, no environment
};

// Looks up an environment variable; std::nullopt when unset or empty.
using EnvLookup = std::function<std::optional<std::string>(const std::string&)>;
std::optional<std::string> ProcessEnv(const std::string& name);

}  // namespace spatialpin

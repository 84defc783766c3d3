#include "spatialpin/models/registry.h"

#include <cstdlib>

#include <fmt/format.h>

#include "spatialpin/models/backends/openai_vlm.h"
#include "spatialpin/models/backends/vlm_cassette.h"
#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Applies the command line's overrides to every request on its way in.
class AdjustedVlm : public Vlm {
 public:
  AdjustedVlm(std::unique_ptr<Vlm> inner, const VlmOptions& options) : inner_(std::move(inner)), options_(options) {}
  std::string Name() const override { return inner_->Name(); }
  std::string Model() const override { return inner_->Model(); }
  VlmReply Complete(const VlmRequest& request) const override {
    VlmRequest r = request;
    if (options_.temperature) r.temperature = *options_.temperature;
    if (options_.max_tokens) r.max_tokens = *options_.max_tokens;
    for (size_t m = 0; m < r.messages.size(); ++m)
      for (size_t i = 0; i < r.messages[m].images.size(); ++i)
        r.messages[m].images[i] = ShrinkVlmImage(
            r.messages[m].images[i], options_.max_image_side,
            fmt::format("{}, stage '{}': message {} image {}", inner_->Name(), r.stage, m + 1, i + 1));
    return inner_->Complete(r);
  }

 private:
  std::unique_ptr<Vlm> inner_;
  VlmOptions options_;
};

std::string Setting(const std::string& given, const char* variable, const EnvLookup& env) {
  if (!given.empty()) return given;
  return env(variable).value_or("");
}

}  // namespace

std::optional<std::string> ProcessEnv(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (!value || !*value) return std::nullopt;
  return std::string(value);
}

std::unique_ptr<Vlm> MakeVlm(const VlmOptions& options, const EnvLookup& env) {
  if (options.temperature && (*options.temperature < 0 || *options.temperature > 2))
    throw Error(fmt::format("--vlm-temperature {}: expected a value in [0, 2]", *options.temperature));
  if (options.max_tokens && *options.max_tokens < 1)
    throw Error(fmt::format("--vlm-max-tokens {}: expected at least 1", *options.max_tokens));
  if (options.max_image_side < 0)
    throw Error(fmt::format("--vlm-max-image-side {}: expected 0 (keep) or a positive size", options.max_image_side));
  if (options.reprompts < 0 || options.reprompts > 5)
    throw Error(fmt::format("--vlm-reprompts {}: expected 0 to 5", options.reprompts));
  if (!options.record_dir.empty() && !options.replay_dir.empty())
    throw Error("--vlm-record and --vlm-replay: choose one");
  std::unique_ptr<Vlm> vlm;
  if (!options.replay_dir.empty()) {
    vlm = std::make_unique<ReplayVlm>(options.replay_dir, options.model);
  } else {
    OpenAiVlmConfig config;
    config.base_url = Setting(options.base_url, "SPATIALPIN_VLM_BASE_URL", env);
    config.model = Setting(options.model, "SPATIALPIN_VLM_MODEL", env);
    if (config.base_url.empty())
      throw Error("no VLM configured: set SPATIALPIN_VLM_BASE_URL or --vlm-base-url (e.g. https://api.openai.com/v1, "
                  "http://localhost:11434/v1), or answer from cassettes with --vlm-replay DIR");
    if (config.model.empty())
      throw Error("no VLM model configured: set SPATIALPIN_VLM_MODEL or --vlm-model (e.g. gpt-4o)");
    config.api_key = env("SPATIALPIN_VLM_API_KEY").value_or(env("OPENAI_API_KEY").value_or(""));
    config.http = options.http;
    vlm = std::make_unique<OpenAiVlm>(std::move(config));
    if (!options.record_dir.empty()) vlm = std::make_unique<RecordingVlm>(std::move(vlm), options.record_dir);
  }
  return std::make_unique<AdjustedVlm>(std::move(vlm), options);
}

}  // namespace spatialpin

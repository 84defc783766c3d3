#include "spatialpin/cli/vlm_options.h"

namespace spatialpin::cli {

void AddVlmOptions(CLI::App* cmd, VlmOptions* options) {
  const char* group = "VLM (key from SPATIALPIN_VLM_API_KEY or OPENAI_API_KEY)";
  cmd->add_option("--vlm-base-url", options->base_url,
                  "Chat Completions base URL, e.g. https://api.openai.com/v1, http://localhost:11434/v1 "
                  "(default: $SPATIALPIN_VLM_BASE_URL)")
      ->group(group);
  cmd->add_option("--vlm-model", options->model, "Model name, e.g. gpt-4o (default: $SPATIALPIN_VLM_MODEL)")
      ->group(group);
  cmd->add_option_function<double>(
         "--vlm-temperature", [options](double t) { options->temperature = t; },
         "Sampling temperature for every request (default: each stage's own)")
      ->check(CLI::Range(0.0, 2.0))
      ->group(group);
  cmd->add_option_function<int>(
         "--vlm-max-tokens", [options](int n) { options->max_tokens = n; },
         "Reply token limit for every request (default: each stage's own)")
      ->check(CLI::PositiveNumber)
      ->group(group);
  cmd->add_option("--vlm-timeout", options->http.timeout_s, "Seconds per request attempt (at least 0.001)")
      ->check(CLI::Range(0.001, 1e6))  // below 1 ms libcurl would read 0: no timeout at all
      ->capture_default_str()
      ->group(group);
  cmd->add_option("--vlm-max-image-side", options->max_image_side,
                  "Shrink images to this longer side in pixels before sending (0: as they are; the paper's "
                  "640 x 480 by default)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(group);
  cmd->add_option("--vlm-reprompts", options->reprompts,
                  "Ask again this many times, with the parser's complaint, when a reply cannot be read")
      ->check(CLI::Range(0, 5))
      ->capture_default_str()
      ->group(group);
  auto* record = cmd->add_option("--vlm-record", options->record_dir,
                                 "Store every request and reply as a cassette in DIR")
                     ->group(group);
  cmd->add_option("--vlm-replay", options->replay_dir,
                  "Answer from the cassettes in DIR: no network, no key")
      ->excludes(record)
      ->group(group);
}

}  // namespace spatialpin::cli

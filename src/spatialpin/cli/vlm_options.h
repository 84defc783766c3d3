#pragma once

#include <CLI/CLI.hpp>

#include "spatialpin/models/registry.h"

namespace spatialpin::cli {

// Adds --vlm-base-url, --vlm-model, --vlm-temperature, --vlm-max-tokens,
// --vlm-timeout, --vlm-max-image-side, --vlm-record DIR and --vlm-replay DIR
// to `cmd`; parsing fills `options`, which must outlive the parse. Build the
// VLM in the command's callback with MakeVlm(*options), which adds the
// environment (and the key, which has no flag).
void AddVlmOptions(CLI::App* cmd, VlmOptions* options);

}  // namespace spatialpin::cli

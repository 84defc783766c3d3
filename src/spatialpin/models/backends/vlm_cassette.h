#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "spatialpin/models/vlm.h"

namespace spatialpin {

// What identifies a request in a cassette: the model, the messages (each
// image replaced by its MIME type, byte count and SHA-256), temperature and
// max_tokens. Neither the key, the base URL nor the stage is part of it.
nlohmann::json CanonicalVlmRequest(const std::string& model, const VlmRequest& request);

// SHA-256 (hex) of CanonicalVlmRequest's compact JSON with sorted keys:
// stable across runs and machines.
std::string VlmRequestHash(const std::string& model, const VlmRequest& request);

// DIR/<stage>-<first 16 hex digits of the hash>.json
std::filesystem::path CassettePath(const std::filesystem::path& dir, const std::string& stage, const std::string& hash);

// Passes each request to `inner` and stores it with the reply in a cassette
// file {"format", "stage", "hash", "request": canonical summary, "reply"},
// written atomically; the directory is created when missing. Nothing is
// written for a request that fails.
class RecordingVlm : public Vlm {
 public:
  RecordingVlm(std::unique_ptr<Vlm> inner, std::filesystem::path dir);
  std::string Name() const override;
  std::string Model() const override { return inner_->Model(); }
  VlmReply Complete(const VlmRequest& request) const override;

 private:
  std::unique_ptr<Vlm> inner_;
  std::filesystem::path dir_;
};

// Answers from the cassettes in `dir`, with no network and no environment.
// Requests are hashed with `model`; when empty, with the model all the
// cassettes in `dir` were recorded with (an error if they name several). A
// request with no cassette is an Error naming the stage and the hash and
// saying to record it.
class ReplayVlm : public Vlm {
 public:
  explicit ReplayVlm(std::filesystem::path dir, std::string model = "");
  std::string Name() const override;
  std::string Model() const override { return model_; }
  VlmReply Complete(const VlmRequest& request) const override;

 private:
  std::filesystem::path dir_;
  std::string model_;
};

}  // namespace spatialpin

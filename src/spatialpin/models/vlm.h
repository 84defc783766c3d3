#pragma once

#include <string>
#include <vector>

namespace spatialpin {

// An image attached to a message, already encoded (PNG or JPEG bytes).
struct VlmImage {
  std::string mime;   // "image/png" or "image/jpeg"
  std::string bytes;  // the encoded file
};

// One turn of a conversation. A stage's request carries the earlier stages'
// turns (user and assistant) so their results are in the model's context.
struct VlmMessage {
  std::string role;  // "system", "user" or "assistant"
  std::string text;
  std::vector<VlmImage> images;
};

struct VlmRequest {
  std::string stage;  // "objects", "canonicalize", "context", "answer", ...; named in errors
  std::vector<VlmMessage> messages;
  double temperature = 0;
  int max_tokens = 1024;
};

struct VlmReply {
  std::string text;
  std::string model;  // as the server reported it
  int prompt_tokens = 0;
  int completion_tokens = 0;
  std::string finish_reason;  // "stop", "length", ... when the server said
};

// A vision-language model behind a chat interface. Implementations: the
// OpenAI-compatible HTTP client, and the cassette recorder/replayer that wrap
// it. Errors are spatialpin::Error naming the backend, the stage and the
// problem, never the API key.
// Thread safety: every method is const and may be called from several
// threads at once on one instance (serve and batch share one per process);
// an implementation that holds mutable state guards it itself.
class Vlm {
 public:
  virtual ~Vlm() = default;
  virtual std::string Name() const = 0;
  virtual VlmReply Complete(const VlmRequest& request) const = 0;
  // The model requests go to; part of a cassette's request hash.
  virtual std::string Model() const { return ""; }
};

}  // namespace spatialpin

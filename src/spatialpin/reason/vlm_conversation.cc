#include "spatialpin/reason/vlm_conversation.h"

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/json_file.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSchema = "spatialpin-vlm-conversation/1";
constexpr const char* kTranscript = "vlm_transcript.json";

std::string Extension(const std::string& mime) { return mime == "image/jpeg" ? "jpg" : "png"; }

}  // namespace

bool HoldsVlmConversation(const fs::path& dir) { return fs::exists(dir / kTranscript); }

void WriteVlmConversation(const VlmPipeline& conversation, const fs::path& dir) {
  nlohmann::json turns = nlohmann::json::array();
  const auto& history = conversation.History();
  for (size_t t = 0; t < history.size(); ++t) {
    const VlmMessage& m = history[t];
    nlohmann::json images = nlohmann::json::array();
    for (size_t k = 0; k < m.images.size(); ++k) {
      const std::string rel = fmt::format("vlm_images/{}_{}.{}", t, k, Extension(m.images[k].mime));
      fs::create_directories(dir / "vlm_images");
      WriteFileAtomic(dir / rel, m.images[k].bytes);
      images.push_back(rel);
    }
    turns.push_back({{"role", m.role}, {"text", m.text}, {"images", images}});
  }
  WriteFileAtomic(dir / "vlm_context.txt", conversation.Context() + "\n");
  WriteJsonFileAtomic(dir / kTranscript, {{"schema", kSchema}, {"context", conversation.Context()}, {"turns", turns}});
}

SavedConversation ReadVlmConversation(const fs::path& dir) {
  const fs::path path = dir / kTranscript;
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonAt at(doc, path.string());
  if (at["schema"].String() != kSchema) at["schema"].Fail(fmt::format("must be \"{}\"", kSchema));
  SavedConversation saved;
  saved.context = at["context"].String();
  const JsonAt turns = at["turns"];
  for (size_t t = 0; t < turns.ArraySize(); ++t) {
    VlmMessage m{turns[t]["role"].String(), turns[t]["text"].String(), {}};
    const JsonAt images = turns[t]["images"];
    for (size_t k = 0; k < images.ArraySize(); ++k) {
      const std::string rel = images[k].String();
      if (rel.find("..") != std::string::npos || fs::path(rel).is_absolute())
        images[k].Fail("must name a file inside the folder");
      m.images.push_back({rel.ends_with(".jpg") ? "image/jpeg" : "image/png", ReadFileBytes(dir / rel)});
    }
    saved.history.push_back(std::move(m));
  }
  return saved;
}

}  // namespace spatialpin

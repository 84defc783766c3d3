#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spatialpin/models/vlm.h"
#include "spatialpin/reason/vlm_pipeline.h"

namespace spatialpin {

// A VLM conversation after its context stage, as the scene stage saves it so
// that later stages resume it instead of re-sending the context:
//   vlm_transcript.json  {"schema": "spatialpin-vlm-conversation/1", "context": paragraph,
//                         "turns": [{"role", "text", "images": ["vlm_images/<turn>_<k>.png", ...]}]}
//   vlm_images/          every image exactly as it was sent
//   vlm_context.txt      the context paragraph, for people
struct SavedConversation {
  std::vector<VlmMessage> history;
  std::string context;
};

void WriteVlmConversation(const VlmPipeline& conversation, const std::filesystem::path& dir);
// Throws naming the file for a missing or malformed transcript or image.
SavedConversation ReadVlmConversation(const std::filesystem::path& dir);
bool HoldsVlmConversation(const std::filesystem::path& dir);

}  // namespace spatialpin

// VLM replies: the chat-completions body, then its text through every stage's parser.
#include "fuzz/fuzz_support.h"
#include "spatialpin/models/backends/openai_vlm.h"
#include "spatialpin/reason/reply_parsers.h"
#include "spatialpin/reason/task_replies.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace spatialpin;
  const std::string reply = fuzz::Text(data, size);
  fuzz::Refusing([&] { ParseChatCompletion(reply, "fuzz"); });
  fuzz::Refusing([&] { ParseObjectsReply(reply); });
  fuzz::Refusing([&] { ParseCanonicalizeReply(reply); });
  fuzz::Refusing([&] { ParseContextReply(reply); });
  fuzz::Refusing([&] { ParseAnswerReply(reply); });
  fuzz::Refusing([&] { ParseTasksReply(reply, 0); });
  fuzz::Refusing([&] { ParseGraspReply(reply); });
  fuzz::Refusing([&] { FindLengthsM(reply); });
  return 0;
}

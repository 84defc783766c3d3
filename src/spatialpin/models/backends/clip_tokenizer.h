#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace spatialpin {

// CLIP's byte-level BPE tokenizer (also OWL-ViT's): whitespace collapsed and text lower-cased
// as Python does, split by CLIP's pre-tokenisation pattern, each piece's UTF-8 bytes mapped to
// printable characters, "</w>" appended to its last one, then merged by rank. Encode is
// thread-safe; copies share the loaded files and the word cache.
class ClipTokenizer {
 public:
  // vocab.json (token -> id) and merges.txt (a "#version" first line is skipped), as CLIP/OWL-ViT ship them.
  static ClipTokenizer Load(const std::filesystem::path& vocab_json, const std::filesystem::path& merges_txt);
  struct Encoding { std::vector<int64_t> ids; std::vector<int64_t> attention_mask; };
  // <|startoftext|> tokens <|endoftext|>, truncated to context_length (keeping the end token), padded with pad_id.
  Encoding Encode(const std::string& text, int context_length, int64_t pad_id = 0) const;

  struct Files;  // the parsed vocab and merge ranks (defined in the .cc)
  struct Cache;  // BPE results of words already seen

 private:
  ClipTokenizer(std::shared_ptr<const Files> files, std::shared_ptr<Cache> cache);

  std::shared_ptr<const Files> files_;
  std::shared_ptr<Cache> cache_;
};

}  // namespace spatialpin

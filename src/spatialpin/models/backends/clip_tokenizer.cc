#include "spatialpin/models/backends/clip_tokenizer.h"

#include <array>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <queue>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "spatialpin/models/backends/unicode_tables.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

struct ClipTokenizer::Files {
  std::unordered_map<std::string, int64_t> vocab;
  std::unordered_map<std::string, int> merge_rank;  // key: "left right"
  std::array<std::string, 256> byte_unit;          // UTF-8 of the printable character for each byte
  int64_t start_id = 0;
  int64_t end_id = 0;
};

struct ClipTokenizer::Cache {
  std::mutex mutex;
  std::unordered_map<std::string, std::vector<int64_t>> words;
};

namespace {

constexpr std::string_view kStartToken = "<|startoftext|>";
constexpr std::string_view kEndToken = "<|endoftext|>";
constexpr std::string_view kEndOfWord = "</w>";
// Bounds: CLIP's files are about 2 MB; cached words are short and few.
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;
constexpr std::size_t kMaxCachedWordBytes = 64;
constexpr std::size_t kMaxCachedWords = 1 << 16;

std::string ReadFile(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path.string() + ": cannot read: " + ec.message());
  if (size > kMaxFileBytes) {
    throw Error(path.string() + ": " + std::to_string(size) + " bytes, more than a tokenizer file can be (" +
                std::to_string(kMaxFileBytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Quoted and cut short, so an error about a huge line stays readable.
std::string Quote(std::string_view s) {
  constexpr std::size_t kMax = 60;
  return "\"" + std::string(s.substr(0, kMax)) + (s.size() > kMax ? "...\"" : "\"");
}

// CLIP's reversible map from bytes to printable characters: printable Latin-1 bytes stand for
// themselves, the others (controls, space, soft hyphen) take U+0100 onwards in byte order.
std::array<std::string, 256> ByteUnits() {
  std::array<std::string, 256> units;
  char32_t next = 256;
  for (int b = 0; b < 256; ++b) {
    const bool printable = (b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || (b >= 0xAE && b <= 0xFF);
    unicode::AppendUtf8(printable ? static_cast<char32_t>(b) : next++, units[b]);
  }
  return units;
}

std::unordered_map<std::string, int64_t> ParseVocab(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number beyond double
    throw Error(path.string() + ": not JSON: " + e.what());
  }
  if (!json.is_object()) throw Error(path.string() + ": expected an object of token -> id");
  std::unordered_map<std::string, int64_t> vocab;
  std::unordered_map<int64_t, std::string> token_of_id;
  for (const auto& [token, id] : json.items()) {
    if (!id.is_number_integer() || id.get<int64_t>() < 0) {
      throw Error(path.string() + ": token " + Quote(token) + ": id must be a non-negative integer, got " +
                  id.dump().substr(0, 60));
    }
    const int64_t value = id.get<int64_t>();
    if (const auto [it, fresh] = token_of_id.emplace(value, token); !fresh) {
      throw Error(path.string() + ": tokens " + Quote(it->second) + " and " + Quote(token) + " share id " +
                  std::to_string(value));
    }
    vocab.emplace(token, value);
  }
  return vocab;
}

std::unordered_map<std::string, int> ParseMerges(const std::filesystem::path& path,
                                                 const std::unordered_map<std::string, int64_t>& vocab,
                                                 const std::filesystem::path& vocab_path) {
  const std::string text = ReadFile(path);
  std::unordered_map<std::string, int> ranks;
  std::size_t begin = 0;
  int line_number = 0;
  int rank = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number == 1 && line.starts_with("#version")) continue;
    const std::size_t space = line.find(' ');
    if (space == 0 || space == std::string_view::npos || space + 1 == line.size() ||
        line.find(' ', space + 1) != std::string_view::npos) {
      throw Error(path.string() + ":" + std::to_string(line_number) +
                  ": expected two tokens separated by one space, got " + Quote(line));
    }
    const std::string left(line.substr(0, space)), right(line.substr(space + 1));
    for (const std::string& token : {left, right, left + right}) {
      if (!vocab.contains(token)) {
        throw Error(path.string() + ":" + std::to_string(line_number) + ": token " + Quote(token) + " is not in " +
                    vocab_path.string());
      }
    }
    // A repeated merge keeps its last rank, as CLIP's dict(zip(merges, range(...))) does.
    ranks[left + " " + right] = rank++;
  }
  return ranks;
}

int64_t RequireToken(const std::unordered_map<std::string, int64_t>& vocab, const std::string& token,
                     const std::filesystem::path& vocab_path, const std::string& what) {
  const auto it = vocab.find(token);
  if (it == vocab.end()) throw Error(vocab_path.string() + ": missing " + what + " " + Quote(token));
  return it->second;
}

// Byte-pair merges of one pre-token by rank. Equivalent to CLIP's loop (take the lowest-ranked
// adjacent pair, merge all its occurrences left to right, repeat) in O(n log n): a heap of
// candidate pairs, stale ones skipped, and each rank's occurrences merged as one batch so pairs
// formed meanwhile wait for the next round as they do in CLIP.
std::vector<int64_t> BytePairIds(const ClipTokenizer::Files& files, std::string_view word) {
  const int n = static_cast<int>(word.size());
  std::vector<std::string> symbol(n);
  for (int i = 0; i < n; ++i) symbol[i] = files.byte_unit[static_cast<uint8_t>(word[i])];
  symbol[n - 1] += kEndOfWord;
  std::vector<int> next(n), prev(n);
  std::vector<bool> alive(n, true);
  for (int i = 0; i < n; ++i) {
    next[i] = i + 1 < n ? i + 1 : -1;
    prev[i] = i - 1;
  }
  const auto rank_at = [&](int left) {
    if (left < 0 || next[left] < 0) return -1;
    const auto it = files.merge_rank.find(symbol[left] + " " + symbol[next[left]]);
    return it == files.merge_rank.end() ? -1 : it->second;
  };
  using Candidate = std::pair<int, int>;  // rank, left symbol
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
  const auto push = [&](int left) {
    if (const int r = rank_at(left); r >= 0) heap.emplace(r, left);
  };
  for (int i = 0; i + 1 < n; ++i) push(i);
  std::vector<int> batch;
  while (!heap.empty()) {
    const int rank = heap.top().first;
    batch.clear();
    while (!heap.empty() && heap.top().first == rank) {
      batch.push_back(heap.top().second);
      heap.pop();
    }
    for (const int left : batch) {  // ascending positions: left-to-right, non-overlapping
      if (!alive[left] || rank_at(left) != rank) continue;
      const int right = next[left];
      symbol[left] += symbol[right];
      alive[right] = false;
      next[left] = next[right];
      if (next[right] >= 0) prev[next[right]] = left;
      push(prev[left]);
      push(left);
    }
  }
  std::vector<int64_t> ids;
  for (int i = 0; i >= 0; i = next[i]) ids.push_back(files.vocab.at(symbol[i]));
  return ids;
}

// CLIP's pre-tokenisation, a scanner standing for the pattern
//   <|startoftext|>|<|endoftext|>|'s|'t|'re|'ve|'m|'ll|'d|[\p{L}]+|[\p{N}]|[^\s\p{L}\p{N}]+
// (case-insensitive, so "'ſ" is a contraction too): at each position the first alternative
// that matches wins, spaces between pieces are skipped.
class PreTokenizer {
 public:
  explicit PreTokenizer(std::u32string_view text) : text_(text) {}

  // The next piece as UTF-8, or false at the end.
  bool Next(std::string& piece) {
    while (pos_ < text_.size() && unicode::IsSpace(text_[pos_])) ++pos_;
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    pos_ += MatchLength();
    piece.clear();
    for (std::size_t i = start; i < pos_; ++i) unicode::AppendUtf8(text_[i], piece);
    return true;
  }

 private:
  bool At(std::size_t at, std::string_view ascii) const {
    if (at + ascii.size() > text_.size()) return false;
    for (std::size_t i = 0; i < ascii.size(); ++i) {
      if (text_[at + i] != static_cast<char32_t>(ascii[i])) return false;
    }
    return true;
  }

  std::size_t MatchLength() const {
    for (std::string_view special : {kStartToken, kEndToken}) {
      if (At(pos_, special)) return special.size();
    }
    if (text_[pos_] == U'\'' && pos_ + 1 < text_.size()) {
      const char32_t c = text_[pos_ + 1];
      if (c == U's' || c == U'\u017F' || c == U't' || c == U'm' || c == U'd') return 2;
      for (std::string_view two : {"re", "ve", "ll"}) {
        if (At(pos_ + 1, two)) return 3;
      }
    }
    const auto run = [&](auto&& belongs) {
      std::size_t end = pos_;
      while (end < text_.size() && belongs(text_[end])) ++end;
      return end - pos_;
    };
    if (unicode::IsLetter(text_[pos_])) return run(unicode::IsLetter);
    if (unicode::IsNumber(text_[pos_])) return 1;
    return run([](char32_t c) { return !unicode::IsSpace(c) && !unicode::IsLetter(c) && !unicode::IsNumber(c); });
  }

  std::u32string_view text_;
  std::size_t pos_ = 0;
};

// CLIP's whitespace_clean: runs of \s become one space, then str.strip().
std::u32string CollapseWhitespace(std::u32string_view text) {
  std::u32string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    if (unicode::IsSpace(text[i])) {
      while (i < text.size() && unicode::IsSpace(text[i])) ++i;
      out.push_back(U' ');
    } else {
      out.push_back(text[i++]);
    }
  }
  std::size_t first = 0, last = out.size();
  while (first < last && unicode::IsStrippedSpace(out[first])) ++first;
  while (last > first && unicode::IsStrippedSpace(out[last - 1])) --last;
  return out.substr(first, last - first);
}

}  // namespace

ClipTokenizer::ClipTokenizer(std::shared_ptr<const Files> files, std::shared_ptr<Cache> cache)
    : files_(std::move(files)), cache_(std::move(cache)) {}

ClipTokenizer ClipTokenizer::Load(const std::filesystem::path& vocab_json, const std::filesystem::path& merges_txt) {
  auto files = std::make_shared<Files>();
  files->vocab = ParseVocab(vocab_json);
  files->byte_unit = ByteUnits();
  // Every piece merges down to byte units and merge results, so with these present (and each
  // merge's result checked) Encode never meets a token outside the vocab.
  for (int b = 0; b < 256; ++b) {
    std::ostringstream what;
    what << "token for byte 0x" << std::hex << b;
    RequireToken(files->vocab, files->byte_unit[b], vocab_json, what.str());
    RequireToken(files->vocab, files->byte_unit[b] + std::string(kEndOfWord), vocab_json,
                 what.str() + " ending a word");
  }
  files->start_id = RequireToken(files->vocab, std::string(kStartToken), vocab_json, "special token");
  files->end_id = RequireToken(files->vocab, std::string(kEndToken), vocab_json, "special token");
  files->merge_rank = ParseMerges(merges_txt, files->vocab, vocab_json);
  return ClipTokenizer(std::move(files), std::make_shared<Cache>());
}

ClipTokenizer::Encoding ClipTokenizer::Encode(const std::string& text, int context_length, int64_t pad_id) const {
  if (context_length < 2) {
    throw Error("CLIP tokenizer: context length " + std::to_string(context_length) +
                " leaves no room for the start and end tokens (at least 2)");
  }
  const std::size_t room = static_cast<std::size_t>(context_length) - 2;  // tokens between start and end
  const std::u32string clean = unicode::ToLower(CollapseWhitespace(unicode::DecodeUtf8(text)));
  Encoding encoding;
  std::vector<int64_t>& ids = encoding.ids;
  ids.push_back(files_->start_id);
  PreTokenizer pieces(clean);
  std::string piece;
  // Pieces after the context is full are never merged: long text costs one pass over it.
  while (ids.size() - 1 < room && pieces.Next(piece)) {
    if (piece == kStartToken || piece == kEndToken) {
      ids.push_back(piece == kStartToken ? files_->start_id : files_->end_id);
      continue;
    }
    std::vector<int64_t> word;
    {
      std::lock_guard lock(cache_->mutex);
      if (const auto it = cache_->words.find(piece); it != cache_->words.end()) word = it->second;
    }
    if (word.empty()) {
      word = BytePairIds(*files_, piece);
      if (piece.size() <= kMaxCachedWordBytes) {
        std::lock_guard lock(cache_->mutex);
        if (cache_->words.size() >= kMaxCachedWords) cache_->words.clear();
        cache_->words.emplace(piece, word);
      }
    }
    ids.insert(ids.end(), word.begin(), word.end());
  }
  if (ids.size() - 1 > room) ids.resize(room + 1);
  ids.push_back(files_->end_id);
  encoding.attention_mask.assign(ids.size(), 1);
  ids.resize(context_length, pad_id);
  encoding.attention_mask.resize(context_length, 0);
  return encoding;
}

}  // namespace spatialpin

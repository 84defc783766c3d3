#include "spatialpin/models/backends/clip_tokenizer.h"

#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

const std::filesystem::path kData =
    std::filesystem::path(SPATIALPIN_SOURCE_DIR) / "src/spatialpin/models/testdata/clip_tokenizer";

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string FromHex(const std::string& hex) {
  std::string bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

ClipTokenizer Committed() { return ClipTokenizer::Load(kData / "vocab.json", kData / "merges.txt"); }

// expected.json holds what scripts/make_clip_tokenizer_files.py's Python reference (CLIP's
// algorithm on Python's str.lower and the regex module) gives for each text.
TEST(ClipTokenizer, MatchesTheReferenceTokenSequences) {
  const ClipTokenizer tokenizer = Committed();
  const auto expected = nlohmann::json::parse(ReadText(kData / "expected.json"));
  ASSERT_GE(expected["cases"].size(), 20u);
  for (const auto& c : expected["cases"]) {
    const std::string text = FromHex(c["hex"].get<std::string>());
    const auto encoding = tokenizer.Encode(text, c["context_length"].get<int>(), c["pad_id"].get<int64_t>());
    const std::string shown = c.value("text", c["hex"].get<std::string>());
    EXPECT_EQ(encoding.ids, c["ids"].get<std::vector<int64_t>>()) << "text: " << shown;
    EXPECT_EQ(encoding.attention_mask, c["attention_mask"].get<std::vector<int64_t>>()) << "text: " << shown;
  }
}

// The OWL-ViT test model's saved outputs were computed from these ids; the C++ must give the same.
TEST(ClipTokenizer, GivesTheOwlVitTestModelsQueryIds) {
  const auto owlvit = nlohmann::json::parse(ReadText(kData / "../torchscript/owlvit_tiny_expected.json"));
  const ClipTokenizer tokenizer = ClipTokenizer::Load(kData / "../torchscript" / owlvit["vocab"].get<std::string>(),
                                                      kData / "../torchscript" / owlvit["merges"].get<std::string>());
  ASSERT_EQ(owlvit["queries"].size(), 3u);
  for (std::size_t i = 0; i < owlvit["queries"].size(); ++i) {
    const auto encoding = tokenizer.Encode(owlvit["queries"][i].get<std::string>(), owlvit["context_length"].get<int>(),
                                           owlvit["pad_id"].get<int64_t>());
    EXPECT_EQ(encoding.ids, owlvit["input_ids"][i].get<std::vector<int64_t>>());
    EXPECT_EQ(encoding.attention_mask, owlvit["attention_mask"][i].get<std::vector<int64_t>>());
  }
}

TEST(ClipTokenizer, StartAndEndTokensAreTheSpecialIds) {
  const auto vocab = nlohmann::json::parse(ReadText(kData / "vocab.json"));
  const auto encoding = Committed().Encode("a red mug", 8);
  EXPECT_EQ(encoding.ids.front(), vocab["<|startoftext|>"].get<int64_t>());
  EXPECT_EQ(encoding.ids[4], vocab["<|endoftext|>"].get<int64_t>());
  EXPECT_EQ(encoding.ids[1], vocab["a</w>"].get<int64_t>());
  EXPECT_THAT(encoding.attention_mask, ::testing::ElementsAre(1, 1, 1, 1, 1, 0, 0, 0));
}

// Pieces past the context are never merged, so a huge text costs one pass and gives the same
// tokens as its beginning.
TEST(ClipTokenizer, LongTextIsTruncatedToItsFirstTokens) {
  const ClipTokenizer tokenizer = Committed();
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "the red mug is left of the blue bowl ";
  const auto head = tokenizer.Encode(text.substr(0, 400), 16);
  EXPECT_EQ(tokenizer.Encode(text, 16).ids, head.ids);
  EXPECT_EQ(head.ids.back(), tokenizer.Encode("", 2).ids.back());
  EXPECT_THAT(head.attention_mask, ::testing::Each(1));

  std::string word;
  for (int i = 0; i < 20000; ++i) word += "redmugbluebowl";
  const auto one_word = tokenizer.Encode(word, 77);
  EXPECT_EQ(one_word.ids, tokenizer.Encode(word + " and more", 77).ids);
  EXPECT_THAT(one_word.attention_mask, ::testing::Each(1));
}

TEST(ClipTokenizer, ConcurrentEncodesAgreeAndCopiesShareTheFiles) {
  const ClipTokenizer tokenizer = Committed();
  const ClipTokenizer copy = tokenizer;  // NOLINT(performance-unnecessary-copy-initialization)
  const std::vector<std::string> texts = {"a red mug", "the blue bowl is behind the bottle", "xylophone 12 \u00e9cole"};
  std::vector<std::vector<int64_t>> expected;
  for (const auto& t : texts) expected.push_back(tokenizer.Encode(t, 16).ids);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      for (int round = 0; round < 200; ++round) {
        for (std::size_t i = 0; i < texts.size(); ++i) {
          if ((k % 2 ? copy : tokenizer).Encode(texts[i], 16).ids != expected[i]) ++mismatches[k];
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_THAT(mismatches, ::testing::Each(0));
}

TEST(ClipTokenizer, ContextLengthMustHoldStartAndEnd) {
  const ClipTokenizer tokenizer = Committed();
  EXPECT_THAT(testing::ErrorOf([&] { tokenizer.Encode("a", 1); }), ::testing::HasSubstr("context length 1"));
  EXPECT_THAT(testing::ErrorOf([&] { tokenizer.Encode("a", -5); }), ::testing::HasSubstr("context length -5"));
}

class ClipTokenizerFiles : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    vocab_ = dir_ / "vocab.json";
    merges_ = dir_ / "merges.txt";
    WriteText(vocab_, ReadText(kData / "vocab.json"));
    WriteText(merges_, ReadText(kData / "merges.txt"));
  }
  ClipTokenizer Load() const { return ClipTokenizer::Load(vocab_, merges_); }
  std::filesystem::path vocab_, merges_;
};

TEST_F(ClipTokenizerFiles, VersionLineIsOptionalAndWindowsLineEndsAreRead) {
  const auto reference = Committed().Encode("the robot picks up the red mug", 16).ids;
  std::string merges = ReadText(kData / "merges.txt");
  merges = merges.substr(merges.find('\n') + 1);
  WriteText(merges_, merges);
  EXPECT_EQ(Load().Encode("the robot picks up the red mug", 16).ids, reference);
  std::string crlf;
  for (char c : "#version: 0.2\n" + merges) {
    if (c == '\n') crlf += '\r';
    if (c != '\0') crlf += c;
  }
  WriteText(merges_, crlf);
  EXPECT_EQ(Load().Encode("the robot picks up the red mug", 16).ids, reference);
}

// CLIP merges every occurrence of the best pair before it looks at pairs those merges formed.
// With "aa a" ranked above "a a", "aaaaaa" (a a a a a a</w>) first becomes aa aa a a</w>, then
// aa aaa a</w>; merging greedily one pair at a time would give aaa aa a</w> instead.
TEST_F(ClipTokenizerFiles, EachRankIsMergedEverywhereBeforeTheNext) {
  const auto committed = nlohmann::json::parse(ReadText(kData / "vocab.json"));
  nlohmann::json vocab = nlohmann::json::object();
  for (const auto& [token, id] : committed.items()) {
    if (id.get<int64_t>() < 512) vocab[token] = id;
  }
  vocab["aa"] = 512;
  vocab["aaa"] = 513;
  vocab["<|startoftext|>"] = 514;
  vocab["<|endoftext|>"] = 515;
  WriteText(vocab_, vocab.dump());
  WriteText(merges_, "#version: 0.2\naa a\na a\n");
  EXPECT_THAT(Load().Encode("aaaaaa", 6).ids,
              ::testing::ElementsAre(514, 512, 513, vocab["a</w>"].get<int64_t>(), 515, 0));
}

TEST_F(ClipTokenizerFiles, MissingFilesAreNamed) {
  std::filesystem::remove(vocab_);
  testing::ExpectErrorNaming([&] { Load(); }, vocab_, "cannot read");
  WriteText(vocab_, ReadText(kData / "vocab.json"));
  std::filesystem::remove(merges_);
  testing::ExpectErrorNaming([&] { Load(); }, merges_, "cannot read");
}

TEST_F(ClipTokenizerFiles, VocabThatIsNotJsonNamesTheLine) {
  WriteText(vocab_, "{\"a\": 1,\n\"b\": 2,\n\"c\" 3}");
  testing::ExpectErrorNaming([&] { Load(); }, vocab_, "not JSON");
  EXPECT_THAT(testing::ErrorOf([&] { Load(); }), ::testing::HasSubstr("line 3"));
  WriteText(vocab_, "[1, 2]");
  testing::ExpectErrorNaming([&] { Load(); }, vocab_, "expected an object");
  WriteText(vocab_, "{\"a\": 1.5}");
  testing::ExpectErrorNaming([&] { Load(); }, vocab_, "token \"a\": id must be a non-negative integer");
  WriteText(vocab_, "{\"a\": 1, \"b\": 1}");
  testing::ExpectErrorNaming([&] { Load(); }, vocab_, "share id 1");
}

TEST_F(ClipTokenizerFiles, VocabWithoutAByteOrSpecialTokenIsRejected) {
  auto vocab = nlohmann::json::parse(ReadText(kData / "vocab.json"));
  vocab.erase("q</w>");
  WriteText(vocab_, vocab.dump());
  testing::ExpectErrorNaming([&] { Load(); }, vocab_, "missing token for byte 0x71 ending a word \"q</w>\"");
  vocab = nlohmann::json::parse(ReadText(kData / "vocab.json"));
  vocab.erase("<|endoftext|>");
  WriteText(vocab_, vocab.dump());
  testing::ExpectErrorNaming([&] { Load(); }, vocab_, "missing special token \"<|endoftext|>\"");
}

TEST_F(ClipTokenizerFiles, BadMergeLinesNameFileAndLine) {
  const std::string merges = ReadText(kData / "merges.txt");
  std::size_t third_line = 0;  // after the version line and two merges
  for (int i = 0; i < 3; ++i) third_line = merges.find('\n', third_line) + 1;
  const std::string header_and_two = merges.substr(0, third_line);
  for (const std::string bad : {"th", "t h e", " th", "th ", ""}) {
    WriteText(merges_, header_and_two + bad + "\nr e\n");
    testing::ExpectErrorNaming([&] { Load(); }, merges_.string() + ":4", "expected two tokens separated by one space");
  }
  WriteText(merges_, header_and_two + "z q</w>\n");
  testing::ExpectErrorNaming([&] { Load(); }, merges_.string() + ":4", "token \"zq</w>\" is not in " + vocab_.string());
  WriteText(merges_, header_and_two + "z nosuchtoken\n");
  testing::ExpectErrorNaming([&] { Load(); }, merges_.string() + ":4", "token \"nosuchtoken\" is not in");
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/batch/batch_manifest.h"

#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::batch {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class BatchManifest : public testing::TempDirTest {
 protected:
  void MakeFrame(const fs::path& dir) {
    fs::create_directories(dir);
    WriteFileAtomic(dir / "rgb.png", "x");  // only its name matters to the manifest
  }
};

TEST_F(BatchManifest, JsonlPathsAreRelativeToTheManifestAndNamesSorted) {
  MakeFrame(dir_ / "data" / "b");
  MakeFrame(dir_ / "data" / "a");
  WriteFileAtomic(dir_ / "data" / "m.jsonl",
                  "{\"frame\": \"b/\", \"questions\": [\"q1\", \"q2\"]}\n\n"
                  "{\"frame\": \"a\", \"name\": \"first\"}\n");
  const auto items = ReadBatchManifest(dir_ / "data" / "m.jsonl", {"extra"});
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].name, "b");
  EXPECT_EQ(items[0].frame, fs::absolute(dir_ / "data" / "b"));
  EXPECT_THAT(items[0].questions, ElementsAre("q1", "q2", "extra"));
  EXPECT_EQ(items[1].name, "first");
  EXPECT_EQ(items[1].frame, fs::absolute(dir_ / "data" / "a"));
  EXPECT_THAT(items[1].questions, ElementsAre("extra"));
}

TEST_F(BatchManifest, AFolderListsItsFrameFolders) {
  MakeFrame(dir_ / "set" / "scene_0001");
  MakeFrame(dir_ / "set" / "scene_0000");
  fs::create_directories(dir_ / "set" / "notes");  // no image: not a frame
  const auto items = ReadBatchManifest(dir_ / "set");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].name, "scene_0000");
  EXPECT_EQ(items[1].name, "scene_0001");
  EXPECT_TRUE(items[0].questions.empty());
}

TEST_F(BatchManifest, BadManifestsNameTheFileAndTheEntry) {
  const fs::path m = dir_ / "m.jsonl";
  WriteFileAtomic(m, "{\"frame\": \"a\"}\n{\"questions\": []}\n");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(m); }, m, "entry 2: expected {\"frame\"");
  WriteFileAtomic(m, "{\"frame\": \"a\", \"questions\": [3]}\n");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(m); }, m, "array of strings");
  WriteFileAtomic(m, "{\"frame\": \"x/a\"}\n{\"frame\": \"y/a\"}\n");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(m); }, m, "two frames are named 'a'");
  WriteFileAtomic(m, "{\"frame\": \"a\", \"name\": \"../up\"}\n");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(m); }, m, "cannot be an output folder name");
  WriteFileAtomic(m, "not json\n");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(m); }, m, ":1: not JSON");
  WriteFileAtomic(m, "\n");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(m); }, m, "no frames");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(dir_ / "missing"); }, dir_ / "missing", "no such manifest");
  MakeFrame(dir_ / "f");
  testing::ExpectErrorNaming([&] { ReadBatchManifest(dir_ / "f"); }, dir_ / "f", "is a frame folder");
}

TEST(Shard, ParsesIOverNAndRejectsTheRest) {
  const Shard s = ParseShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "-1/3", "1", "1/0", "a/b", "1/2/3", "1 /2", ""})
    EXPECT_THAT(testing::ErrorOf([&] { ParseShard(bad); }), HasSubstr("expected i/N")) << bad;
}

TEST(Shard, ShardsPartitionTheSortedItemsByIndexModN) {
  std::vector<BatchItem> items;
  for (int i = 0; i < 11; ++i) items.push_back({"f" + std::to_string(100 + i), {}, {}});
  std::set<std::string> all;
  for (int k = 0; k < 3; ++k) {
    const auto part = SelectShard(items, {k, 3});
    EXPECT_EQ(part.size(), k < 2 ? 4u : 3u);
    for (size_t j = 0; j < part.size(); ++j) {
      EXPECT_EQ(part[j].name, items[k + 3 * j].name);
      EXPECT_TRUE(all.insert(part[j].name).second) << "in two shards: " << part[j].name;
    }
  }
  EXPECT_EQ(all.size(), items.size());
}

}  // namespace
}  // namespace spatialpin::batch

#include "spatialpin/run/stage_runner.h"

#include <cstdio>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/sha256.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Two chained stages: "copy" copies the input file, "count" writes its length.
class StageRunner : public spatialpin::testing::TempDirTest {
 protected:
  std::vector<StageDef> Stages(const std::string& suffix = "") {
    const fs::path copy_out = StageDir(dir_ / "out", 1, "copy") / "copy.txt";
    return {
        {1, "copy", {dir_ / "in.txt"}, {{"suffix", suffix}}, "cp",
         [this, suffix](const StageContext& ctx) {
           ++runs_["copy"];
           WriteFileAtomic(ctx.dir / "copy.txt", ReadFileBytes(dir_ / "in.txt") + suffix);
           return std::vector<std::string>{"copy.txt"};
         }},
        {2, "count", {copy_out}, nlohmann::json::object(), "wc",
         [this, copy_out](const StageContext& ctx) {
           ++runs_["count"];
           WriteFileAtomic(ctx.dir / "n.txt", std::to_string(ReadFileBytes(copy_out).size()));
           return std::vector<std::string>{"n.txt", "../summary.txt"};
         }},
    };
  }
  std::vector<StageOutcome> Run(const std::vector<StageDef>& stages, const std::string& from = "") {
    return RunStages(dir_ / "out", stages, RunOptions{from, nullptr});
  }
  void SetUp() override {
    TempDirTest::SetUp();
    WriteFileAtomic(dir_ / "in.txt", "hello");
    fs::create_directories(dir_ / "out");
    WriteFileAtomic(dir_ / "out" / "summary.txt", "beside the stages");
  }
  std::map<std::string, int> runs_;
};

TEST_F(StageRunner, WritesManifestsWithInputDigestsAndSkipsUnchangedStages) {
  const auto first = Run(Stages());
  ASSERT_EQ(first.size(), 2u);
  EXPECT_FALSE(first[0].skipped);
  EXPECT_EQ(first[0].dir, dir_ / "out" / "01_copy");
  const nlohmann::json m = ReadStageManifest(dir_ / "out" / "02_count").value();
  EXPECT_EQ(m["schema"], kStageManifestSchema);
  EXPECT_EQ(m["backend"], "wc");
  EXPECT_EQ(m["inputs"]["01_copy/copy.txt"], Sha256Hex("hello"));  // relative to the run folder
  EXPECT_EQ(m["outputs"], nlohmann::json({"02_count/n.txt", "summary.txt"}));
  EXPECT_EQ(ReadStageManifest(dir_ / "out" / "01_copy").value()["inputs"][(dir_ / "in.txt").string()],
            Sha256Hex("hello"));
  const std::string manifest_bytes = ReadFileBytes(dir_ / "out" / "02_count" / "manifest.json");

  const auto again = Run(Stages());
  EXPECT_TRUE(again[0].skipped);
  EXPECT_TRUE(again[1].skipped);
  EXPECT_EQ(runs_["copy"], 1);
  EXPECT_EQ(runs_["count"], 1);
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "02_count" / "manifest.json"), manifest_bytes);
}

TEST_F(StageRunner, AChangedParameterRerunsThatStageAndAChangedOutputTheNext) {
  Run(Stages());
  Run(Stages("!"));  // copy's parameters changed, so its output and count's input did
  EXPECT_EQ(runs_["copy"], 2);
  EXPECT_EQ(runs_["count"], 2);
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "02_count" / "n.txt"), "6");
  WriteFileAtomic(dir_ / "in.txt", "hello");  // same bytes, newer file: nothing to do
  Run(Stages("!"));
  EXPECT_EQ(runs_["copy"], 2);
}

TEST_F(StageRunner, ReRunsAStageWhoseOutputIsGoneOrWhoseManifestIsMissing) {
  Run(Stages());
  fs::remove(dir_ / "out" / "02_count" / "n.txt");
  Run(Stages());
  EXPECT_EQ(runs_["copy"], 1);
  EXPECT_EQ(runs_["count"], 2);
  fs::remove(dir_ / "out" / "01_copy" / "manifest.json");
  Run(Stages());
  EXPECT_EQ(runs_["copy"], 2);
  EXPECT_EQ(runs_["count"], 2);  // copy wrote the same bytes
}

TEST_F(StageRunner, ARerunRemovesOnlyWhatTheManifestListsAndRefusesToTouchTheRest) {
  Run(Stages());
  // A user's file in a stage folder (issue 16: once deleted by the re-run without a word).
  WriteFileAtomic(dir_ / "out" / "02_count" / "chapter1.tex", "mine");
  const std::string e = spatialpin::testing::ErrorOf([&] { Run(Stages("!")); });
  EXPECT_THAT(e, HasSubstr((dir_ / "out" / "02_count" / "chapter1.tex").string()));
  EXPECT_THAT(e, HasSubstr("not ours to remove"));
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "02_count" / "chapter1.tex"), "mine");
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "summary.txt"), "beside the stages");  // outside the stage folder: kept
  fs::remove(dir_ / "out" / "02_count" / "chapter1.tex");
  Run(Stages("!"));
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "02_count" / "n.txt"), "6");
}

TEST_F(StageRunner, AFolderThatIsNotOursIsRefusedButAKilledStagesFolderIsCleared) {
  fs::create_directories(dir_ / "out" / "01_copy");
  WriteFileAtomic(dir_ / "out" / "01_copy" / "notes.txt", "mine");
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { Run(Stages()); }), HasSubstr("not ours to remove"));
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "01_copy" / "notes.txt"), "mine");
  fs::remove(dir_ / "out" / "01_copy" / "notes.txt");
  // A stage that failed leaves its marker but no manifest: its partial outputs are ours.
  auto stages = Stages();
  stages[1].run = [](const StageContext& ctx) -> std::vector<std::string> {
    WriteFileAtomic(ctx.dir / "partial.txt", "half");
    throw Error("killed");
  };
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { Run(stages); }), HasSubstr("killed"));
  Run(Stages());
  EXPECT_FALSE(fs::exists(dir_ / "out" / "02_count" / "partial.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "02_count" / "n.txt"));
}

TEST_F(StageRunner, FromRerunsThatStageAndEveryLaterOne) {
  Run(Stages());
  Run(Stages(), "count");
  EXPECT_EQ(runs_["copy"], 1);
  EXPECT_EQ(runs_["count"], 2);
  Run(Stages(), "copy");
  EXPECT_EQ(runs_["copy"], 2);
  EXPECT_EQ(runs_["count"], 3);
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { Run(Stages(), "scene"); }),
              HasSubstr("--from scene: no such stage in this run (stages: copy, count)"));
}

TEST_F(StageRunner, AFailingStageNamesItselfAndLeavesNoManifest) {
  auto stages = Stages();
  stages[1].run = [](const StageContext&) -> std::vector<std::string> { throw Error("disk full"); };
  EXPECT_EQ(spatialpin::testing::ErrorOf([&] { Run(stages); }), "stage count: disk full");
  EXPECT_FALSE(ReadStageManifest(dir_ / "out" / "02_count"));
  fs::remove(dir_ / "in.txt");
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { Run(Stages()); }), HasSubstr("stage copy: input "));
}

TEST_F(StageRunner, FolderDigestsSeeNamesAndContents) {
  fs::create_directories(dir_ / "f" / "sub");
  WriteFileAtomic(dir_ / "f" / "a.txt", "a");
  WriteFileAtomic(dir_ / "f" / "sub" / "b.txt", "b");
  const std::string d = DigestPath(dir_ / "f");
  EXPECT_EQ(d, DigestPath(dir_ / "f"));
  fs::rename(dir_ / "f" / "sub" / "b.txt", dir_ / "f" / "sub" / "c.txt");
  EXPECT_NE(DigestPath(dir_ / "f"), d);
  fs::rename(dir_ / "f" / "sub" / "c.txt", dir_ / "f" / "sub" / "b.txt");
  EXPECT_EQ(DigestPath(dir_ / "f"), d);
  WriteFileAtomic(dir_ / "f" / "a.txt", "A");
  EXPECT_NE(DigestPath(dir_ / "f"), d);
  EXPECT_EQ(FilesUnder(dir_ / "f"), (std::vector<std::string>{"a.txt", "sub/b.txt"}));
}

TEST(RunProgress, PlainLinesInALogAndALiveLineOnATerminal) {
  for (const bool live : {false, true}) {
    char* buffer = nullptr;
    size_t size = 0;
    std::FILE* stream = open_memstream(&buffer, &size);
    {
      RunProgress p(stream, live);
      p.StageSkipped(1, 3, "input", "unchanged");
      p.StageStarted(2, 3, "scene", 12.0);
      p.Detail("object 3 (mug)");
      p.StageFinished("done");
    }
    std::fclose(stream);
    const std::string text(buffer, size);
    std::free(buffer);
    EXPECT_THAT(text, HasSubstr("[1/3] input: skipped (unchanged)\n"));
    EXPECT_THAT(text, HasSubstr("[2/3] scene: done in "));
    if (live) {
      EXPECT_THAT(text, HasSubstr("\r\033[K[2/3] scene: object 3 (mug) · "));
      EXPECT_THAT(text, HasSubstr("(last run 12 s)"));
    } else {
      EXPECT_THAT(text, HasSubstr("[2/3] scene: started (last run took 12 s)\n[2/3] scene: object 3 (mug)\n"));
      EXPECT_EQ(text.find('\r'), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace spatialpin

// `spatialpin import qa` then `eval vqa`, as the README's "Real frames" runs
// them, on the real samples in ../shared/data/real/ (absent in a user's clone:
// that test then skips with a message).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using spatialpin::testing::Quote;
using spatialpin::testing::RunCli;

class ImportQa : public spatialpin::testing::TempDirTest {};

const fs::path kYcbv = fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real" / "ycbv-scene50-im629";

TEST_F(ImportQa, BuildsABenchmarkEvalVqaScores) {
  if (!fs::exists(kYcbv)) GTEST_SKIP() << kYcbv << " is absent (../shared is not part of a user's clone)";
  ASSERT_EQ(RunCli("import ycbv " + Quote(kYcbv) + " -o " + Quote(dir_ / "ycbv"), dir_).code, 0);
  const auto built = RunCli("import qa " + Quote(dir_ / "ycbv") + " -o " + Quote(dir_ / "qa"), dir_);
  ASSERT_EQ(built.code, 0) << built.err;
  EXPECT_THAT(built.out, HasSubstr("questions over 1 frames"));
  const auto run =
      RunCli("eval vqa --bench " + Quote(dir_ / "qa" / "bench.jsonl") + " -o " + Quote(dir_ / "vqa") + " --json", dir_);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json summary = ReadJsonFile(dir_ / "vqa" / "summary.json");
  const nlohmann::json& all = summary["metrics"]["all"];
  EXPECT_GT(all["questions"].get<int>(), 5);
  // Given meshes and the dataset's masks: every answer has a number, and the
  // qualitative ones are at least mostly right (not a strict bar: the mustard
  // bottle's box is derived).
  EXPECT_EQ(all["output_number_rate"], 1.0);
  EXPECT_GE(all["qualitative_accuracy"].get<double>(), 0.5);
}

TEST_F(ImportQa, NamesAFolderWithoutGroundTruth) {
  fs::create_directories(dir_ / "frames" / "a");
  const auto r = RunCli("import qa " + Quote(dir_ / "frames") + " -o " + Quote(dir_ / "qa"), dir_);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr((dir_ / "frames").string() + ": no gt.json"));
  EXPECT_FALSE(fs::exists(dir_ / "qa" / "bench.jsonl"));
}

}  // namespace
}  // namespace spatialpin::cli

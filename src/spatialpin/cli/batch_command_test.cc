// `spatialpin batch` and `spatialpin export` as a user runs them, including a
// run killed with SIGKILL midway and resumed.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using spatialpin::testing::CompletionBody;
using spatialpin::testing::FakeOpenAiServer;
using spatialpin::testing::ScriptedReply;
using ::testing::HasSubstr;

std::vector<json> JsonLines(const fs::path& path) {
  std::vector<json> out;
  std::istringstream in(ReadFileBytes(path));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

class BatchCli : public TempDirTest {
 protected:
  // `scenes` small synth frames and a manifest asking each its first synth question.
  fs::path MakeDataset(int scenes) {
    const CliResult synth = RunCli(fmt::format("synth --scenes {} --seed 8 --width 160 --height 120 --max-objects 2 "
                                               "--threads 1 -o {}",
                                               scenes, Quote(dir_ / "synth")),
                                   dir_);
    EXPECT_EQ(synth.code, 0) << synth.err;
    std::string manifest;
    for (int i = 0; i < scenes; ++i) {
      const std::string name = fmt::format("scene_{:04d}", i);
      const json q = JsonLines(dir_ / "synth" / name / "questions.jsonl").at(0);
      manifest += json({{"frame", "synth/" + name}, {"questions", {q["question"]}}}).dump() + "\n";
    }
    WriteFileAtomic(dir_ / "manifest.jsonl", manifest);
    return dir_ / "manifest.jsonl";
  }
  static constexpr const char* kFast = "--icosphere-level 1 --threads 1";

  static int Finished(const fs::path& out) {
    int n = 0;
    if (!fs::exists(out)) return 0;
    for (const auto& e : fs::directory_iterator(out)) n += fs::exists(e.path() / "result.json");
    return n;
  }
};

TEST_F(BatchCli, AKilledRunResumesWithoutRedoingFinishedFrames) {
  constexpr int kScenes = 6;
  const fs::path manifest = MakeDataset(kScenes);
  const CliResult ref = RunCli(fmt::format("batch {} -o {} {}", Quote(manifest), Quote(dir_ / "ref"), kFast), dir_);
  ASSERT_EQ(ref.code, 0) << ref.err;

  const fs::path out = dir_ / "killed";
  {
    CliProcess run({"batch", manifest.string(), "-o", out.string(), "--icosphere-level", "1", "--threads", "1"},
                   dir_ / "killed.err");
    ASSERT_TRUE(run.started());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (Finished(out) < 2 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    run.Signal(SIGKILL);
    EXPECT_EQ(run.Wait(), -SIGKILL);
  }
  const int finished = Finished(out);
  ASSERT_GE(finished, 2);
  ASSERT_LT(finished, kScenes) << "the run ended before it could be killed midway";
  EXPECT_FALSE(fs::exists(out / "summary.jsonl"));
  std::map<std::string, fs::file_time_type> kept;
  for (const auto& e : fs::directory_iterator(out))
    if (fs::exists(e.path() / "result.json")) kept[e.path().filename()] = fs::last_write_time(e.path() / "scene.json");

  const CliResult resumed = RunCli(fmt::format("batch {} -o {} {}", Quote(manifest), Quote(out), kFast), dir_);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr(fmt::format("{} ok ({} finished earlier), 0 failed", kScenes, finished)));
  for (const auto& [name, mtime] : kept) {
    EXPECT_EQ(fs::last_write_time(out / name / "scene.json"), mtime) << name << " was redone";
    EXPECT_THAT(resumed.err, HasSubstr(name + " ok")) << name;
  }
  // The end result is the uninterrupted run's.
  for (int i = 0; i < kScenes; ++i) {
    const std::string name = fmt::format("scene_{:04d}", i);
    for (const char* f : {"scene.json", "answers.jsonl", "context.txt"})
      EXPECT_EQ(ReadFileBytes(out / name / f), ReadFileBytes(dir_ / "ref" / name / f)) << name << "/" << f;
  }
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(e.path().filename().string().ends_with(".partial")) << e.path();
  const auto a = JsonLines(out / "summary.jsonl"), b = JsonLines(dir_ / "ref" / "summary.jsonl");
  ASSERT_EQ(a.size(), static_cast<size_t>(kScenes));
  ASSERT_EQ(b.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i)
    for (const char* field : {"name", "status", "objects", "objects_ok", "questions", "answered"})
      EXPECT_EQ(a[i][field], b[i][field]) << i << " " << field;
}

TEST_F(BatchCli, ShardsSplitTheDatasetAndABadFrameFailsAlone) {
  const fs::path manifest = MakeDataset(4);
  WriteFileAtomic(dir_ / "synth" / "scene_0002" / "rgb.png", "corrupt");
  const fs::path out = dir_ / "out";
  const CliResult s0 = RunCli(fmt::format("batch {} -o {} --shard 0/2 {}", Quote(manifest), Quote(out), kFast), dir_);
  EXPECT_EQ(s0.code, 1);  // scene_0002 is in shard 0
  EXPECT_THAT(s0.out, HasSubstr("failed frames (1 of 2)"));
  EXPECT_THAT(s0.out, HasSubstr("scene_0002  " + (dir_ / "synth" / "scene_0002" / "rgb.png").string()));
  EXPECT_THAT(s0.err, HasSubstr("1 of 2 frames failed"));
  const CliResult s1 = RunCli(fmt::format("batch {} -o {} --shard 1/2 {}", Quote(manifest), Quote(out), kFast), dir_);
  EXPECT_EQ(s1.code, 0) << s1.err;
  const auto names = [](const fs::path& summary) {
    std::vector<std::string> n;
    for (const json& j : JsonLines(summary)) n.push_back(j["name"]);
    return n;
  };
  EXPECT_THAT(names(out / "summary.shard-0-of-2.jsonl"), ::testing::ElementsAre("scene_0000", "scene_0002"));
  EXPECT_THAT(names(out / "summary.shard-1-of-2.jsonl"), ::testing::ElementsAre("scene_0001", "scene_0003"));
  for (const char* ok : {"scene_0000", "scene_0001", "scene_0003"}) EXPECT_TRUE(fs::exists(out / ok / "scene.json"));
  EXPECT_FALSE(fs::exists(out / "scene_0002"));

  const CliResult bad = RunCli(fmt::format("batch {} -o {} --shard 2/2", Quote(manifest), Quote(out)), dir_);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("--shard '2/2'"));
  fs::create_directories(dir_ / "foreign");
  WriteFileAtomic(dir_ / "foreign" / "mine.txt", "x");
  const CliResult foreign = RunCli(fmt::format("batch {} -o {}", Quote(manifest), Quote(dir_ / "foreign")), dir_);
  EXPECT_EQ(foreign.code, 1);
  EXPECT_THAT(foreign.err, HasSubstr("holds no batch.json"));
}

TEST_F(BatchCli, TheVlmStagesRunPerFrameUnderTheRateLimitAndReplayOffline) {
  const fs::path manifest = MakeDataset(3);
  // One reply every stage parses (objects, a shot angle, a context paragraph),
  // so the two jobs may take them in any order.
  const std::string reply =
      "Object 0: name=first thing; color=red; texture=matte; location=left\n"
      "Object 1: name=second thing; color=blue; texture=glossy; location=right\n"
      "Conclusion: horizontal";
  constexpr double kRps = 3;
  const std::string vlm = fmt::format("--vlm --vlm-model test-model --vlm-rps {} -j 2 {}", kRps, kFast);
  std::vector<FakeOpenAiServer::Received> received;
  {
    // Shard 0/2 is scene_0000 and scene_0002.
    FakeOpenAiServer server(std::vector<ScriptedReply>(8, {200, CompletionBody(reply)}));
    const CliResult r =
        RunCli(fmt::format("batch {} -o {} --shard 0/2 {} --vlm-base-url {} --vlm-record {}", Quote(manifest),
                           Quote(dir_ / "live"), vlm, server.BaseUrl(), Quote(dir_ / "cassette")),
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    received = server.received();
  }
  // Objects, canonicalization and context for each frame, each with its image, then its question.
  ASSERT_EQ(received.size(), 8u);
  for (const auto& q : received) EXPECT_THAT(q.body["messages"].dump(), HasSubstr("data:image/png;base64,"));
  // A token every 1/rps s after the first: the eighth request cannot come
  // sooner than 7/rps after the first one's token (less the first's trip).
  const double span = std::chrono::duration<double>(received.back().at - received.front().at).count();
  EXPECT_GE(span, 6 / kRps) << "8 requests at most " << kRps << " per second";

  // Offline, the whole dataset: the recorded frames replay their context;
  // scene_0001 was never recorded and fails alone, saying so.
  const CliResult replay = RunCli(fmt::format("batch {} -o {} {} --vlm-replay {}", Quote(manifest),
                                              Quote(dir_ / "replay"), vlm, Quote(dir_ / "cassette")),
                                  dir_);
  EXPECT_EQ(replay.code, 1);
  EXPECT_THAT(replay.out, HasSubstr("failed frames (1 of 3)"));
  EXPECT_THAT(replay.out, HasSubstr("scene_0001"));
  EXPECT_THAT(replay.out, HasSubstr("--vlm-record"));
  for (const char* name : {"scene_0000", "scene_0002"}) {
    EXPECT_EQ(ReadFileBytes(dir_ / "replay" / name / "vlm_context.txt"), reply + "\n") << name;
    EXPECT_TRUE(fs::exists(dir_ / "replay" / name / "vlm_transcript.json")) << name;
    EXPECT_EQ(ReadFileBytes(dir_ / "replay" / name / "scene.json"), ReadFileBytes(dir_ / "live" / name / "scene.json"))
        << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "replay" / "scene_0001"));

  const CliResult no_vlm = RunCli(fmt::format("batch {} -o {} --vlm-rps 2", Quote(manifest), Quote(dir_ / "x")), dir_);
  EXPECT_EQ(no_vlm.code, 1);
  EXPECT_THAT(no_vlm.err, HasSubstr("--vlm-rps"));
}

TEST_F(BatchCli, ExportWritesTrainingRecords) {
  MakeDataset(2);
  const fs::path file = dir_ / "train.jsonl";
  const CliResult r = RunCli(fmt::format("export {} --format llava -o {}", Quote(dir_ / "synth"), Quote(file)), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto records = JsonLines(file);
  const size_t questions = JsonLines(dir_ / "synth" / "scene_0000" / "questions.jsonl").size() +
                           JsonLines(dir_ / "synth" / "scene_0001" / "questions.jsonl").size();
  EXPECT_EQ(records.size(), questions);
  EXPECT_THAT(r.out, HasSubstr(fmt::format("wrote {} llava records", questions)));
  EXPECT_EQ(records[0]["image"], "synth/scene_0000/rgb.png");
  const CliResult again = RunCli(fmt::format("export {} -o {}", Quote(dir_ / "synth"), Quote(file)), dir_);
  EXPECT_EQ(again.code, 1);
  EXPECT_THAT(again.err, HasSubstr("exists"));
  const CliResult bad =
      RunCli(fmt::format("export {} --format alpaca -o {}", Quote(dir_ / "synth"), Quote(dir_ / "x.jsonl")), dir_);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("openai or llava"));
}

}  // namespace
}  // namespace spatialpin::testing

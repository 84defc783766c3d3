#include "spatialpin/batch/batch_runner.h"

#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/batch/batch_test_frames.h"
#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/file_lock.h"
#include "spatialpin/util/temp_dir_test.h"
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib

namespace spatialpin::batch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class BatchRunner : public spatialpin::testing::TempDirTest {
 protected:
  // Three frames, each asked its first two synth questions and one that is no template.
  std::vector<BatchItem> Items() {
    testing::WriteSmallSynthFrames(dir_ / "synth", 3);
    auto items = ReadBatchManifest(dir_ / "synth", {"what colour is the sky?"});
    for (BatchItem& item : items) {
      const auto qs = vqa::ReadJsonLines(item.frame / "questions.jsonl");
      for (size_t k = 0; k < 2 && k < qs.size(); ++k)
        item.questions.insert(item.questions.begin() + k, qs[k]["question"].get<std::string>());
    }
    return items;
  }
  std::vector<std::string> Lines(const fs::path& path) {
    std::vector<std::string> lines;
    std::istringstream in(ReadFileBytes(path));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }
};

TEST_F(BatchRunner, WritesWhatSceneAndAskGiveForEveryFrame) {
  const auto items = Items();
  const BatchOptions options = testing::FastOptions();
  const BatchReport report = RunBatch(items, dir_ / "out", options);
  ASSERT_EQ(report.frames.size(), 3u);
  EXPECT_EQ(report.Failed(), 0) << FailureTable(report);
  EXPECT_EQ(FailureTable(report), "");
  const auto summary = Lines(dir_ / "out" / "summary.jsonl");
  ASSERT_EQ(summary.size(), 3u);
  for (size_t i = 0; i < items.size(); ++i) {
    const fs::path out = dir_ / "out" / items[i].name;
    // The same reconstruction and answers as the library calls `scene` and `ask` make.
    Frame frame = LoadFrame(items[i].frame);
    const Scene expected = ReconstructScene(frame, testing::FastReconstruct());
    nlohmann::json written = SceneToJson(ReadSceneJson(out / "scene.json")), direct = SceneToJson(expected);
    ASSERT_EQ(written["objects"].size(), direct["objects"].size());
    // scene.json keeps ~16 digits: equal to the last bit or two.
    for (size_t k = 0; k < direct["objects"].size(); ++k) {
      EXPECT_EQ(written["objects"][k]["status"], direct["objects"][k]["status"]);
      for (const char* field : {"center_m", "size_m"})
        for (size_t d = 0; d < 3; ++d)
          EXPECT_NEAR(written["objects"][k][field][d].get<double>(), direct["objects"][k][field][d].get<double>(), 1e-12)
              << field;
    }
    for (const char* f : {"context.txt", "axes.png", "scene.glb", "result.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
    const auto answers = Lines(out / "answers.jsonl");
    ASSERT_EQ(answers.size(), items[i].questions.size());
    for (size_t k = 0; k < answers.size(); ++k)
      EXPECT_EQ(nlohmann::json::parse(answers[k]),
                AnswerToJson(items[i].questions[k], AnswerGeometric(expected, items[i].questions[k])));
    const FrameResult r = FrameResultFromJson(nlohmann::json::parse(summary[i]), "summary");
    EXPECT_EQ(r.name, items[i].name);
    EXPECT_TRUE(r.ok);
    EXPECT_EQ(r.objects, static_cast<int>(expected.objects.size()));
    EXPECT_EQ(r.questions, 3);
    EXPECT_EQ(r.answered, 2);  // the sky is no template
    EXPECT_FALSE(r.resumed);
  }
  EXPECT_FALSE(fs::exists(dir_ / "out" / ("." + items[0].name + ".partial")));
}

TEST_F(BatchRunner, WithAVlmEachQuestionIsAlsoPutToTheFramesConversation) {
  std::vector<BatchItem> items = Items();
  items.resize(1);
  const nlohmann::json objects_json = nlohmann::json::parse(ReadFileBytes(items[0].frame / "objects.json"));
  std::string objects;
  for (size_t i = 0; i < objects_json.size(); ++i)
    objects += "Object " + std::to_string(i) + ": name=thing; color=red; texture=matte; location=centre\n";
  std::vector<spatialpin::testing::ScriptedReply> script = {
      {200, spatialpin::testing::CompletionBody(objects)},
      {200, spatialpin::testing::CompletionBody("Visual cues: a table.\nConclusion: horizontal")},
      {200, spatialpin::testing::CompletionBody("Things stand on a table.")}};
  for (size_t k = 0; k < items[0].questions.size(); ++k)
    script.push_back({200, spatialpin::testing::CompletionBody("Answer: " + std::to_string(k + 1) + " cm")});
  spatialpin::testing::FakeOpenAiServer vlm(script);
  PipelineOptions po;
  po.reconstruct = testing::FastReconstruct();
  po.vlm = VlmOptions{.base_url = vlm.BaseUrl(), .model = "test-model"};
  const ScenePipeline pipeline(po);
  BatchOptions options;
  options.pipeline = &pipeline;
  const BatchReport report = RunBatch(items, dir_ / "out", options);
  ASSERT_TRUE(report.frames[0].ok) << report.frames[0].reason;
  const auto lines = Lines(dir_ / "out" / report.frames[0].name / "answers.jsonl");
  ASSERT_EQ(lines.size(), items[0].questions.size());
  const auto received = vlm.received();
  ASSERT_EQ(received.size(), 3 + items[0].questions.size());
  for (size_t k = 0; k < lines.size(); ++k) {
    EXPECT_EQ(nlohmann::json::parse(lines[k])["vlm"]["answer"], std::to_string(k + 1) + " cm");
    EXPECT_THAT(received[3 + k].body["messages"].back()["content"].dump(),
                HasSubstr("Question about this scene: " + items[0].questions[k]));
  }
}

TEST_F(BatchRunner, ABadFrameFailsAloneWithItsReason) {
  const auto items = Items();
  WriteFileAtomic(items[0].frame / "rgb.png", "not a png");
  fs::remove(items[2].frame / "depth.png");
  const BatchReport report = RunBatch(items, dir_ / "out", testing::FastOptions());
  ASSERT_EQ(report.frames.size(), 3u);
  EXPECT_FALSE(report.frames[0].ok);
  EXPECT_THAT(report.frames[0].reason, HasSubstr((items[0].frame / "rgb.png").string()));
  EXPECT_TRUE(report.frames[1].ok) << report.frames[1].reason;
  EXPECT_FALSE(report.frames[2].ok);
  EXPECT_THAT(report.frames[2].reason, HasSubstr("depth"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / items[0].name));
  EXPECT_FALSE(fs::exists(dir_ / "out" / ("." + items[0].name + ".partial")));
  EXPECT_TRUE(fs::exists(dir_ / "out" / items[1].name / "result.json"));
  const std::string table = FailureTable(report);
  EXPECT_THAT(table, HasSubstr("failed frames (2 of 3)"));
  EXPECT_THAT(table, HasSubstr(items[0].name + "  " + report.frames[0].reason));
  EXPECT_THAT(table, HasSubstr(items[2].name));
  EXPECT_THAT(table, ::testing::Not(HasSubstr(items[1].name)));
  const auto summary = Lines(dir_ / "out" / "summary.jsonl");
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(nlohmann::json::parse(summary[0])["status"], "failed");
  EXPECT_EQ(nlohmann::json::parse(summary[0])["reason"], report.frames[0].reason);
}

TEST_F(BatchRunner, ARerunSkipsFinishedFramesAndRedoesTheRest) {
  const auto items = Items();
  const fs::path out = dir_ / "out";
  RunBatch(items, out, testing::FastOptions());
  const auto kept = fs::last_write_time(out / items[0].name / "scene.json");
  const std::string redo_bytes = ReadFileBytes(out / items[1].name / "scene.json");
  // What a run killed while building frame 1 leaves: no folder, a partial one.
  fs::remove_all(out / items[1].name);
  fs::create_directories(out / ("." + items[1].name + ".partial"));
  WriteFileAtomic(out / ("." + items[1].name + ".partial") / "scene.json", "{half");
  const BatchReport again = RunBatch(items, out, testing::FastOptions());
  EXPECT_TRUE(again.frames[0].resumed);
  EXPECT_TRUE(again.frames[0].ok);
  EXPECT_FALSE(again.frames[1].resumed);
  EXPECT_TRUE(again.frames[2].resumed);
  EXPECT_EQ(again.Resumed(), 2);
  EXPECT_EQ(fs::last_write_time(out / items[0].name / "scene.json"), kept);
  EXPECT_EQ(ReadFileBytes(out / items[1].name / "scene.json"), redo_bytes);
  EXPECT_FALSE(fs::exists(out / ("." + items[1].name + ".partial")));
  // A folder the batch did not finish is not taken for a result, nor overwritten.
  fs::remove(out / items[2].name / "result.json");
  const BatchReport third = RunBatch(items, out, testing::FastOptions());
  EXPECT_FALSE(third.frames[2].ok);
  EXPECT_THAT(third.frames[2].reason, HasSubstr("holds no result.json"));
}

TEST_F(BatchRunner, ResumingWithOtherQuestionsOrParametersRedoesTheFrame) {
  auto items = Items();
  const fs::path out = dir_ / "out";
  RunBatch(items, out, testing::FastOptions());
  const std::string first_answers = ReadFileBytes(out / items[0].name / "answers.jsonl");
  items[0].questions = {"How far apart are object 0 and object 1?"};
  const BatchReport again = RunBatch(items, out, testing::FastOptions());
  EXPECT_FALSE(again.frames[0].resumed);  // other questions: redone, not the old answers kept
  EXPECT_TRUE(again.frames[0].ok);
  EXPECT_EQ(again.frames[0].questions, 1);
  EXPECT_NE(ReadFileBytes(out / items[0].name / "answers.jsonl"), first_answers);
  EXPECT_TRUE(again.frames[1].resumed);
  BatchOptions other = testing::FastOptions();
  other.parameters = {{"depth_lift", true}};
  EXPECT_EQ(RunBatch(items, out, other).Resumed(), 0);  // other flags: every frame redone
  EXPECT_EQ(RunBatch(items, out, other).Resumed(), 3);
}

TEST_F(BatchRunner, ASecondRunOnTheSameFolderIsRefused) {
  const auto items = Items();
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  const FileLock held(out / ".summary.jsonl.lock", "the first run");
  const std::string e = spatialpin::testing::ErrorOf([&] { RunBatch(items, out, testing::FastOptions()); });
  EXPECT_THAT(e, HasSubstr("another run is writing this folder"));
  EXPECT_THAT(e, HasSubstr("the first run"));
  EXPECT_FALSE(fs::exists(out / "summary.jsonl"));
  // Another shard (its own summary) may share the folder.
  BatchOptions shard = testing::FastOptions();
  shard.summary_name = "summary.shard-1-of-2.jsonl";
  EXPECT_EQ(RunBatch(items, out, shard).Failed(), 0);
}

TEST_F(BatchRunner, ConcurrentJobsWriteTheSameOutputs) {
  const auto items = Items();
  BatchOptions options = testing::FastOptions();
  RunBatch(items, dir_ / "one", options);
  options.jobs = 3;
  int calls = 0;
  options.on_frame = [&](const FrameResult&, int done, int total) {
    ++calls;
    EXPECT_EQ(done, calls);
    EXPECT_EQ(total, 3);
  };
  const BatchReport report = RunBatch(items, dir_ / "three", options);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(report.Failed(), 0);
  for (const BatchItem& item : items)
    for (const char* f : {"scene.json", "answers.jsonl", "context.txt"})
      EXPECT_EQ(ReadFileBytes(dir_ / "one" / item.name / f), ReadFileBytes(dir_ / "three" / item.name / f))
          << item.name << "/" << f;
}

TEST_F(BatchRunner, RejectsZeroJobsAndNoPipeline) {
  BatchOptions options = testing::FastOptions();
  options.jobs = 0;
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { RunBatch({}, dir_ / "out", options); }), HasSubstr("--jobs 0"));
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { RunBatch({}, dir_ / "out", BatchOptions{}); }),
              HasSubstr("no scene pipeline"));
}

}  // namespace
}  // namespace spatialpin::batch

#include "spatialpin/batch/training_export.h"

#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/batch/batch_test_frames.h"
#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::batch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using nlohmann::json;

class TrainingExport : public spatialpin::testing::TempDirTest {
 protected:
  std::vector<json> ReadJsonl(const fs::path& path) { return vqa::ReadJsonLines(path); }
};

TEST_F(TrainingExport, SynthQuestionsBecomeOpenAiMessagesWithTheTruthInWords) {
  testing::WriteSmallSynthFrames(dir_ / "synth", 2);
  std::vector<json> questions;
  for (const char* s : {"scene_0000", "scene_0001"})
    for (json q : ReadJsonl(dir_ / "synth" / s / "questions.jsonl")) questions.push_back(q);
  ASSERT_GT(questions.size(), 4u);

  fs::create_directories(dir_ / "train");
  const fs::path file = dir_ / "train" / "set.jsonl";
  EXPECT_EQ(WriteTrainingSet(dir_ / "synth", file, {}), static_cast<int>(questions.size()));
  const auto records = ReadJsonl(file);
  ASSERT_EQ(records.size(), questions.size());
  for (size_t i = 0; i < records.size(); ++i) {
    const json& m = records[i]["messages"];
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0]["role"], "user");
    EXPECT_EQ(m[0]["content"][0], json({{"type", "text"}, {"text", questions[i]["question"]}}));
    EXPECT_EQ(m[0]["content"][1]["type"], "image_url");
    const std::string url = m[0]["content"][1]["image_url"]["url"];
    const std::string scene = questions[i]["frames"][0];
    EXPECT_EQ(url, "../synth/" + scene + "/rgb.png");  // relative to the file's folder
    EXPECT_TRUE(fs::exists(dir_ / "train" / url));
    EXPECT_EQ(m[1]["role"], "assistant");
    const json& truth = questions[i]["answer"];
    const std::string answer = m[1]["content"];
    if (truth["type"] == "yes_no") {
      EXPECT_EQ(answer, truth["value"].get<bool>() ? "Yes." : "No.");
    } else if (truth["type"] == "number") {
      const bool metres = truth["unit"] == "m";
      EXPECT_NEAR(std::stod(answer), (metres ? 100 : 1) * truth["value"].get<double>(), metres ? 0.051 : 0.51) << answer;
      EXPECT_THAT(answer, ::testing::EndsWith(metres ? " cm." : "°."));
    } else {
      EXPECT_EQ(truth["type"], "object");
      EXPECT_THAT(answer, StartsWith("The "));
    }
  }
}

TEST_F(TrainingExport, LlavaConversationsAndAJsonArrayFile) {
  testing::WriteSmallSynthFrames(dir_ / "synth", 1);
  const auto questions = ReadJsonl(dir_ / "synth" / "scene_0000" / "questions.jsonl");
  const fs::path file = dir_ / "set.json";
  ExportOptions options;
  options.format = TrainingFormat::kLlava;
  options.image_root = dir_ / "synth";
  WriteTrainingSet(dir_ / "synth", file, options);
  const json all = json::parse(ReadFileBytes(file));
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), questions.size());
  EXPECT_EQ(all[0]["id"], questions[0]["id"]);
  EXPECT_EQ(all[0]["image"], "scene_0000/rgb.png");
  ASSERT_EQ(all[0]["conversations"].size(), 2u);
  EXPECT_EQ(all[0]["conversations"][0],
            json({{"from", "human"}, {"value", "<image>\n" + questions[0]["question"].get<std::string>()}}));
  EXPECT_EQ(all[0]["conversations"][1]["from"], "gpt");
}

TEST_F(TrainingExport, BatchAnswersWithContextAndDataUrls) {
  testing::WriteSmallSynthFrames(dir_ / "synth", 1);
  auto items = ReadBatchManifest(dir_ / "synth");
  const auto qs = ReadJsonl(items[0].frame / "questions.jsonl");
  items[0].questions = {qs[0]["question"], "what colour is the sky?", "is object 99 left of object 0?"};
  RunBatch(items, dir_ / "out", testing::FastOptions());
  const auto answers = ReadJsonl(dir_ / "out" / "scene_0000" / "answers.jsonl");
  ASSERT_EQ(answers.size(), 3u);

  // Only the template answer goes in: not the sky, not the missing object.
  const auto samples = CollectQaSamples(dir_ / "out");
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].id, "scene_0000/0");
  EXPECT_EQ(samples[0].question, qs[0]["question"]);
  EXPECT_EQ(samples[0].answer, answers[0]["answer"]);
  EXPECT_EQ(samples[0].context, ReadFileBytes(dir_ / "out" / "scene_0000" / "context.txt"));
  EXPECT_EQ(samples[0].image, fs::absolute(items[0].frame / "rgb.png"));

  ExportOptions options;
  options.with_context = true;
  options.data_url = true;
  const json r = SampleToTrainingRecord(samples[0], options);
  const std::string text = r["messages"][0]["content"][0]["text"];
  EXPECT_THAT(text, StartsWith("Scene: " + samples[0].context));
  EXPECT_THAT(text, ::testing::EndsWith("Question: " + samples[0].question));
  const std::string url = r["messages"][0]["content"][1]["image_url"]["url"];
  EXPECT_THAT(url, StartsWith("data:image/png;base64,iVBORw0KGgo"));  // the PNG signature, encoded
  EXPECT_EQ(r["messages"][1]["content"], samples[0].answer);
}

TEST_F(TrainingExport, RefusesWhatItCannotExport) {
  fs::create_directories(dir_ / "empty");
  spatialpin::testing::ExpectErrorNaming([&] { CollectQaSamples(dir_ / "empty"); }, dir_ / "empty", "neither a `spatialpin batch`");
  EXPECT_THAT(spatialpin::testing::ErrorOf([] { ParseTrainingFormat("alpaca"); }), HasSubstr("openai or llava"));
  ExportOptions options;
  options.format = TrainingFormat::kLlava;
  options.data_url = true;
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { WriteTrainingSet(dir_ / "empty", dir_ / "x.jsonl", options); }),
              HasSubstr("only the openai format"));
}

}  // namespace
}  // namespace spatialpin::batch

// `eval vqa` with the VLM answerers on a synth pair (IrSD, two images per
// question), against a real OpenAI-compatible server on loopback: what the
// VLM was sent, and its replies flowing into results.jsonl.

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/temp_dir_test.h"
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib

namespace spatialpin {
namespace {
namespace fs = std::filesystem;
using spatialpin::testing::CompletionBody;
using spatialpin::testing::FakeOpenAiServer;
using spatialpin::testing::Quote;
using spatialpin::testing::RunCli;
using spatialpin::testing::ScriptedReply;
using ::testing::HasSubstr;
using ::testing::Not;

class EvalVqaVlm : public spatialpin::testing::TempDirTest {
 protected:
  fs::path Pair() {
    const fs::path out = dir_ / "pairs";
    EXPECT_EQ(RunCli("synth --pairs --scenes 1 --seed 5 --min-objects 3 --max-objects 3 --width 320 --height 240 -o " +
                         Quote(out),
                     dir_)
                  .code,
              0);
    return out;
  }
  std::vector<nlohmann::json> Results(const fs::path& out) {
    std::vector<nlohmann::json> rows;
    std::ifstream in(out / "results.jsonl");
    for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
    return rows;
  }
  static std::string Vlm(const FakeOpenAiServer& server) {
    return " --vlm-base-url " + server.BaseUrl() + " --vlm-model test-model --icosphere-level 1";
  }
  // The last user turn of each request the server received: its text and how many images came with it.
  static std::vector<std::pair<std::string, int>> Prompts(const FakeOpenAiServer& server) {
    std::vector<std::pair<std::string, int>> prompts;
    for (const auto& r : server.received()) {
      const nlohmann::json& content = r.body["messages"].back()["content"];
      std::pair<std::string, int> p{"", 0};
      if (content.is_string()) p.first = content.get<std::string>();
      else
        for (const auto& part : content) {
          if (part["type"] == "text") p.first += part["text"].get<std::string>();
          else ++p.second;
        }
      prompts.push_back(p);
    }
    return prompts;
  }
};

// Each frame's progressive prompting: objects, shot angle, context.
std::vector<ScriptedReply> ThreeObjectScene() {
  return {{200, CompletionBody("Object 0: name=first thing; color=red; texture=matte; location=left\n"
                               "Object 1: name=second thing; color=blue; texture=glossy; location=centre\n"
                               "Object 2: name=third thing; color=green; texture=rough; location=right")},
          {200, CompletionBody("Visual cues: a table at an angle.\nConclusion: horizontal")},
          {200, CompletionBody("Three things stand on a table.")}};
}

// Enough answers for every question of the pair.
std::vector<ScriptedReply> Answers(const std::string& answer) {
  return std::vector<ScriptedReply>(100, {200, CompletionBody("Reasoning: from what is shown.\nAnswer: " + answer)});
}

// Both frames' progressive prompting, then `answers`.
std::vector<ScriptedReply> PairScript(const std::vector<ScriptedReply>& answers) {
  std::vector<ScriptedReply> script;
  for (int frame = 0; frame < 2; ++frame)
    for (const ScriptedReply& s : ThreeObjectScene()) script.push_back(s);
  script.insert(script.end(), answers.begin(), answers.end());
  return script;
}

TEST_F(EvalVqaVlm, TheVlmAloneSeesTheImagesAndTheQuestionOnly) {
  const fs::path bench = Pair();
  FakeOpenAiServer server(Answers("7 cm"));
  const auto r = RunCli("eval vqa --bench " + Quote(bench) + " --answerer vlm-only -o " + Quote(dir_ / "out") + Vlm(server),
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = Results(dir_ / "out");
  ASSERT_FALSE(rows.empty());
  // No progressive prompting: one request per question, both images and the question, no 3D context.
  const auto prompts = Prompts(server);
  ASSERT_EQ(prompts.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i]["frames"].size(), 2u) << rows[i].dump();
    EXPECT_EQ(rows[i]["reply"], "7 cm");
    EXPECT_EQ(prompts[i].second, 2);
    EXPECT_THAT(prompts[i].first, HasSubstr("Question: " + rows[i]["question"].get<std::string>()));
    EXPECT_THAT(prompts[i].first, Not(HasSubstr("spatial context")));
  }
}

TEST_F(EvalVqaVlm, WithSpatialPinTheVlmGetsBothContextsAndTheCameraChange) {
  const fs::path bench = Pair();
  std::vector<ScriptedReply> script = PairScript(Answers("12 cm"));
  FakeOpenAiServer server(script);
  const auto r =
      RunCli("eval vqa --bench " + Quote(bench) + " --answerer vlm -o " + Quote(dir_ / "out") + Vlm(server), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = Results(dir_ / "out");
  ASSERT_FALSE(rows.empty());
  for (const nlohmann::json& row : rows) {
    EXPECT_TRUE(row.value("error", "").empty()) << row.dump();
    EXPECT_EQ(row["reply"], "12 cm");
  }
  const auto prompts = Prompts(server);
  ASSERT_EQ(prompts.size(), 6 + rows.size());
  for (size_t i = 6; i < prompts.size(); ++i) {
    EXPECT_EQ(prompts[i].second, 2);
    EXPECT_THAT(prompts[i].first, HasSubstr("Which object of the first image is which of the second"));
    EXPECT_THAT(prompts[i].first, HasSubstr("in the first image is Obj 2 in the second."));
    EXPECT_THAT(prompts[i].first, HasSubstr("Question about the change: " + rows[i - 6]["question"].get<std::string>()));
  }
  std::ifstream summary(dir_ / "out" / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(summary)["config"]["answerer"], "vlm");
}

TEST_F(EvalVqaVlm, AnUnreadableAnswerIsAskedAgainWithTheComplaint) {
  // A one-image benchmark of three objects.
  const fs::path bench = dir_ / "synth";
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 5 --min-objects 3 --max-objects 3 --width 320 --height 240 -o " +
                       Quote(bench),
                   dir_)
                .code,
            0);
  std::vector<ScriptedReply> script = ThreeObjectScene();
  script.push_back({200, CompletionBody("I'm sorry, I cannot help with that.")});
  for (const ScriptedReply& s : Answers("5 cm")) script.push_back(s);
  FakeOpenAiServer server(script);
  const auto r = RunCli("eval vqa --bench " + Quote(bench) + " --answerer vlm -o " + Quote(dir_ / "out") + Vlm(server),
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto prompts = Prompts(server);
  ASSERT_GE(prompts.size(), 5u);
  EXPECT_THAT(prompts[3].first, HasSubstr("Question about this scene:"));
  EXPECT_THAT(prompts[4].first, HasSubstr("could not be read: the model declined to answer"));
  EXPECT_EQ(Results(dir_ / "out")[0]["reply"], "5 cm");
}

TEST_F(EvalVqaVlm, CompareWithAVlmAsksItBesideTheGeometricAnswer) {
  const fs::path pair = Pair() / "pair_0000";
  std::vector<ScriptedReply> script =
      PairScript({{200, CompletionBody("Reasoning: the camera is elsewhere.\nAnswer: yes")}});
  FakeOpenAiServer server(script);
  const auto r = RunCli("compare " + Quote(pair / "a") + " " + Quote(pair / "b") +
                            " -q 'Did the camera move?' --json --vlm" + Vlm(server),
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json answer = nlohmann::json::parse(r.out)["answers"][0];
  EXPECT_EQ(answer["question"], "Did the camera move?");
  EXPECT_EQ(answer["vlm"]["answer"], "yes");
  EXPECT_EQ(answer["vlm"]["reasoning"], "the camera is elsewhere.");
  EXPECT_TRUE(answer["answered"].get<bool>());  // the geometric answer stays beside it
  const auto prompts = Prompts(server);
  ASSERT_EQ(prompts.size(), 7u);
  EXPECT_EQ(prompts[6].second, 2);
  EXPECT_THAT(prompts[6].first, HasSubstr("Question about the change: Did the camera move?"));
}

TEST_F(EvalVqaVlm, ARecordedRunReplaysOfflineWithTheSameReplies) {
  const fs::path bench = Pair();
  std::vector<ScriptedReply> script = PairScript(Answers("12 cm"));
  {
    FakeOpenAiServer server(script);
    const auto r = RunCli("eval vqa --bench " + Quote(bench) + " --answerer vlm -o " + Quote(dir_ / "live") + Vlm(server) +
                              " --vlm-record " + Quote(dir_ / "cassette"),
                          dir_);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  // No server now: every request is answered from the cassette.
  const auto r = RunCli("eval vqa --bench " + Quote(bench) + " --answerer vlm -o " + Quote(dir_ / "replay") +
                            " --vlm-model test-model --icosphere-level 1 --vlm-replay " + Quote(dir_ / "cassette"),
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto live = Results(dir_ / "live"), replay = Results(dir_ / "replay");
  ASSERT_EQ(live.size(), replay.size());
  for (size_t i = 0; i < live.size(); ++i) {
    nlohmann::json a = live[i], b = replay[i];
    a.erase("seconds");
    b.erase("seconds");
    EXPECT_EQ(a, b) << i;
  }
}

}  // namespace
}  // namespace spatialpin

// Hostile text for the reason/ parsers (issue 16): each input is refused with
// a short message naming what was wrong, never a crash (std::regex recursion),
// a quadratic blow-up or an internal std:: error.

#include <chrono>

#include <fmt/format.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/reason/answer_test_scene.h"
#include "spatialpin/reason/question_parse.h"
#include "spatialpin/reason/reply_parsers.h"
#include "spatialpin/reason/task_replies.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;

std::string Repeat(std::string_view word, std::size_t times) {
  std::string out;
  out.reserve(word.size() * times);
  for (std::size_t i = 0; i < times; ++i) out += word;
  return out;
}

TEST(HostileText, AHugeQuestionIsRefusedWithAShortMessage) {
  const Scene scene = testing::AnswerTestScene();
  // 100 KB "How far apart are the the the ...": once 5 GB and a 1.25 GB message.
  const std::string question = "How far apart are " + Repeat("the ", 25000) + "?";
  const auto start = std::chrono::steady_clock::now();
  const std::string message = ErrorOf([&] { ParseQuestion(question, scene); });
  EXPECT_THAT(message, HasSubstr("is 100019 bytes long (limit 2000)"));
  EXPECT_LT(message.size(), 500u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));  // wide: milliseconds here
}

TEST(HostileText, UnmatchedPhrasesAreListedOnceAndCapped) {
  const Scene scene = testing::AnswerTestScene();
  // Under the cap but many "the": the listing once grew with the square of the length.
  const std::string question = "How far apart is the red box from " + Repeat("the ", 400) + "?";
  const std::string message = ErrorOf([&] { ParseQuestion(question, scene); });
  EXPECT_THAT(message, HasSubstr("not recognised"));
  EXPECT_LT(message.size(), 1500u);
  const std::string many = "How far apart are the a1 and the a2 and the a3 and the a4 and the a5 and the a6 and the a7?";
  EXPECT_THAT(ErrorOf([&] { ParseQuestion(many, scene); }), HasSubstr("'a5', ...)"));
}

TEST(HostileText, AnEmptyQuestionIsAnError) {
  const Scene scene = testing::AnswerTestScene();
  EXPECT_THAT(ErrorOf([&] { ParseQuestion("", scene); }), HasSubstr("question: is empty"));
  EXPECT_THAT(ErrorOf([&] { ParseQuestion("  ?! ", scene); }), HasSubstr("question: is empty"));
}

TEST(HostileText, HugeObjectNumbersInAQuestionAreErrors) {
  const Scene scene = testing::AnswerTestScene();
  EXPECT_THAT(ErrorOf([&] { ParseQuestion("How tall is object 99999999999999999999?", scene); }),
              HasSubstr("question: object number: '99999999999999999999' is not a number in range"));
  EXPECT_THAT(ErrorOf([&] { ParseQuestion("How tall is the 99999999999th object?", scene); }),
              HasSubstr("not a number in range"));
}

TEST(HostileText, OneLineVlmRepliesOf300KbAreRefusedNotACrash) {
  const std::string line = Repeat("Object 0: name=mug; ", 15000);  // 300 KB, no newline
  EXPECT_THAT(ErrorOf([&] { ParseObjectsReply(line); }), HasSubstr("VLM stage 'objects': the reply line 1 is 300000 bytes long (limit 4096)"));
  EXPECT_THAT(ErrorOf([&] { ParseCanonicalizeReply("Conclusion: " + line); }), HasSubstr("VLM stage 'canonicalize': the reply line 1"));
  EXPECT_THAT(ErrorOf([&] { ParseContextReply(line); }), HasSubstr("VLM stage 'context': the reply line 1"));
  EXPECT_THAT(ErrorOf([&] { ParseAnswerReply(line); }), HasSubstr("VLM stage 'answer': the reply line 1"));
  EXPECT_THAT(ErrorOf([&] { ParseTasksReply("Task name: " + line, 0); }), HasSubstr("VLM stage 'tasks': the reply line 1"));
  EXPECT_THAT(ErrorOf([&] { ParseGraspReply("Grasp height: " + line); }), HasSubstr("VLM stage 'grasp': the reply line 1"));
  // Many short lines beyond the reply cap.
  EXPECT_THAT(ErrorOf([&] { ParseContextReply(Repeat("Context: a mug.\n", 70000)); }),
              HasSubstr("the reply is 1120000 bytes long (limit 1048576)"));
  // Every message quotes at most the start of the reply.
  EXPECT_LT(ErrorOf([&] { ParseObjectsReply(line); }).size(), 1000u);
}

TEST(HostileText, ALongJsonRepliesOnOneLineIsStillRead) {
  // JSON is read without regexes, so one long line of JSON is fine.
  std::string json = "[";
  for (int i = 0; i < 100; ++i)
    json += fmt::format("{}{{\"index\": {}, \"name\": \"object number {} of a long list\", \"color\": \"red\"}}",
                        i ? ", " : "", i, i);
  json += "]";
  ASSERT_GT(json.size(), 4096u);
  EXPECT_EQ(ParseObjectsReply(json).size(), 100u);
}

TEST(HostileText, HugeNumbersInVlmRepliesAreErrors) {
  const std::string digits(400, '9');
  EXPECT_THAT(ErrorOf([&] { ParseObjectsReply("Object " + digits + ": name=mug; color=red"); }),
              HasSubstr("object index: '9999"));
  EXPECT_THAT(ErrorOf([&] { ParseTasksReply("Task name: lift\nManipulating obj: " + digits + "\nDescription: up", 0); }),
              HasSubstr("not a number in range"));
  EXPECT_THAT(ErrorOf([&] { ParseGraspReply("Grasp height: " + digits + "\nDrop height: 2 cm"); }),
              HasSubstr("grasp height: '9999"));
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/reason/prompt_library.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using spatialpin::testing::ErrorOf;

// Each stage's placeholders, exactly: FillPrompt rejects both missing and unused ones.
const std::map<std::string, std::map<std::string, std::string>> kStageValues = {
    {"system", {}},
    {"regions", {{"count", "3"}, {"last", "2"}}},
    {"objects", {{"width", "640"}, {"height", "480"}}},
    {"canonicalize", {{"objects", "Object 0: mug"}, {"scene_size", "1 x 2 x 3"}, {"scene_extent", "width: ..."}}},
    {"context", {{"context", "Obj 0 (mug) spatial context: ..."}, {"max_words", "150"}}},
    {"answer", {{"question", "Is the mug left of the book?"}}},
    {"answer_image_only", {{"images", "The attached image shows a scene."}, {"question", "Is the mug left of the book?"}}},
    {"answer_change", {{"context_a", "Obj 0 (mug) ..."}, {"context_b", "Obj 0 (mug) ... later"},
                       {"change", "The camera moved 3.0 cm"}, {"question", "Did the mug move?"}}},
    {"reprompt", {{"problem", "no shot angle concluded"}}},
    {"tasks", {{"objects", "Object 0: mug\nObject 1: bowl"}, {"object", "0"}, {"object_name", "mug"},
               {"task_mix", "Propose three tasks."}}},
    {"motion", {{"task_name", "Pour"}, {"description", "Pour the mug into the bowl."}, {"object", "0"},
                {"object_name", "mug"}, {"target", "1"}, {"target_name", "bowl"}}},
    {"grasp", {{"pick", "0"}, {"pick_name", "mug"}, {"pick_size", "8 x 8 x 10 cm"}, {"onto", "1"},
               {"onto_name", "box"}, {"onto_size", "20 x 20 x 5 cm"}}},
};

TEST(PromptLibrary, EveryStageHasANonEmptyPromptCompiledIn) {
  EXPECT_THAT(PromptStages(),
              ::testing::UnorderedElementsAre("answer", "answer_change", "answer_image_only", "canonicalize", "context",
                                              "grasp", "motion", "objects", "regions", "reprompt", "system", "tasks"));
  for (std::string_view stage : {kStageSystem, kStageRegions, kStageObjects, kStageCanonicalize, kStageContext, kStageAnswer,
                                 kStageAnswerImageOnly, kStageAnswerChange, kStageTasks, kStageMotion, kStageGrasp,
                                 kReprompt}) {
    const std::string_view text = PromptTemplate(stage);
    EXPECT_GT(text.size(), 100u) << stage;
    EXPECT_EQ(text.find('\0'), std::string_view::npos) << stage;
  }
}

TEST(PromptLibrary, EachStageFillsWithExactlyItsPlaceholders) {
  for (const auto& [stage, values] : kStageValues) {
    const std::string filled = FillPrompt(stage, values);
    for (const auto& [name, value] : values) {
      EXPECT_THAT(filled, HasSubstr(value)) << stage;
      EXPECT_THAT(filled, Not(HasSubstr("{" + name + "}"))) << stage;
    }
  }
}

TEST(PromptLibrary, PromptsAskForTheFormatsTheParsersRead) {
  EXPECT_THAT(PromptTemplate(kStageObjects), HasSubstr("Object 0: name=<name>; color=<colour>; texture=<texture>; location="));
  const std::string_view canon = PromptTemplate(kStageCanonicalize);
  for (const char* s : {"Visual cues:", "Spatial data:", "Conclusion:", "horizontal", "top-down", "bottom-up"})
    EXPECT_THAT(canon, HasSubstr(s));
  EXPECT_THAT(PromptTemplate(kStageAnswer), HasSubstr("Answer:"));
  for (const char* s : {"Task name:", "Manipulating object:", "Interacting object:", "Description:"})
    EXPECT_THAT(PromptTemplate(kStageTasks), HasSubstr(s));
  for (const char* s : {"rotate_self:", "rotate_wref:", "translate_tar_obj:", "translate_direc_axis:", "fixed_towards",
                        "fixed_back", "pitch", "yaw", "roll"})
    EXPECT_THAT(PromptTemplate(kStageMotion), HasSubstr(s));
  for (const char* s : {"Grip:", "Grasp height:", "Drop height:"}) EXPECT_THAT(PromptTemplate(kStageGrasp), HasSubstr(s));
}

TEST(PromptLibrary, MissingPlaceholderIsAnErrorNamingStageAndPlaceholder) {
  const std::string e = ErrorOf([] { FillPrompt("objects", {{"width", "640"}}); });
  EXPECT_THAT(e, HasSubstr("objects"));
  EXPECT_THAT(e, HasSubstr("{height}"));
}

TEST(PromptLibrary, UnusedValueIsAnError) {
  const std::string e = ErrorOf([] { FillPrompt("answer", {{"question", "q"}, {"qestion", "q"}}); });
  EXPECT_THAT(e, HasSubstr("answer"));
  EXPECT_THAT(e, HasSubstr("{qestion}"));
}

TEST(PromptLibrary, UnknownStageNamesTheKnownOnes) {
  const std::string e = ErrorOf([] { PromptTemplate("plan"); });
  EXPECT_THAT(e, HasSubstr("'plan'"));
  EXPECT_THAT(e, HasSubstr("canonicalize"));
}

TEST(FillTemplate, LiteralBracesStayAndValuesAreNotRescanned) {
  EXPECT_EQ(FillTemplate("a {x} {not a placeholder} {} {y}", {{"x", "{y}"}, {"y", "2"}}, "t"),
            "a {y} {not a placeholder} {} 2");
  EXPECT_EQ(FillTemplate("{x}{x}", {{"x", "ab"}}, "t"), "abab");
  EXPECT_EQ(FillTemplate("tail {x", {}, "t"), "tail {x");
}

}  // namespace
}  // namespace spatialpin

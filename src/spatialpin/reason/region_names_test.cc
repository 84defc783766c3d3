#include "spatialpin/reason/region_names.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/reason/prompt_library.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string ErrorOf(std::string_view reply, int count) {
  try {
    ParseRegionNamesReply(reply, count);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ParseRegionNamesReply, TheAskedFormat) {
  EXPECT_THAT(ParseRegionNamesReply("Region 0: power drill\nRegion 1: mustard bottle\nRegion 2: cracker box", 3),
              ElementsAre("power drill", "mustard bottle", "cracker box"));
}

TEST(ParseRegionNamesReply, MarkdownProseAndVariants) {
  const std::string reply =
      "Here are the objects I can see:\n\n- **Region 1**: a banana.\n* Object 0 - \"coffee mug\"\n#2 = unknown\n\nHope this helps!";
  EXPECT_THAT(ParseRegionNamesReply(reply, 4), ElementsAre("coffee mug", "a banana", "object 2", "object 3"));
}

TEST(ParseRegionNamesReply, RejectsWhatCannotBeRight) {
  EXPECT_THAT(ErrorOf("I see a table with some things on it.", 2), HasSubstr("VLM stage 'regions': no line names"));
  EXPECT_THAT(ErrorOf("Region 0: mug\nRegion 5: box", 2), HasSubstr("region 5 does not exist (numbers 0 to 1)"));
  EXPECT_THAT(ErrorOf("Region 0: mug\nRegion 0: box", 2), HasSubstr("region 0 is named twice"));
}

TEST(ParseRegionNamesReply, ThePromptAsksForTheParsedFormat) {
  const std::string filled = FillPrompt(kStageRegions, {{"count", "3"}, {"last", "2"}});
  EXPECT_THAT(filled, HasSubstr("Region <number>: <name>"));
  EXPECT_THAT(filled, HasSubstr("from 0 to 2"));
}

}  // namespace
}  // namespace spatialpin

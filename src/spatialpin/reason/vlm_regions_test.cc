// The set-of-marks stage against a real OpenAI-compatible server on loopback.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/models/backends/openai_vlm.h"
#include "spatialpin/reason/vlm_pipeline.h"
#include "spatialpin/util/error.h"
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib

namespace spatialpin {
namespace {

using spatialpin::testing::CompletionBody;
using spatialpin::testing::FakeOpenAiServer;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(VlmPipelineRegions, NamesTheNumberedRegionsBeforeTheObjectsStage) {
  FakeOpenAiServer server({{200, CompletionBody("Region 0: red box\nRegion 1: green cup")},
                           {200, CompletionBody("Object 0: name=red box; color=red; texture=matte; location=left\n"
                                                "Object 1: name=green cup; color=green; texture=glossy; location=right")}});
  const OpenAiVlm vlm({server.BaseUrl(), "m", ""});
  const cv::Mat image(60, 80, CV_8UC3, cv::Scalar(10, 20, 30)), marked(60, 80, CV_8UC3, cv::Scalar(200, 20, 30));
  VlmPipeline p(vlm, image);
  EXPECT_THAT(p.NameMarkedRegions(marked, 2), ElementsAre("red box", "green cup"));
  EXPECT_EQ(p.UnderstandObjects().size(), 2u);
  const auto received = server.received();
  ASSERT_EQ(received.size(), 2u);
  // The first request carries the image and the marked image, the second
  // the regions turn before its own prompt (the image not sent again).
  const auto& first = received[0].body["messages"].back()["content"];
  int images = 0;
  for (const auto& part : first) images += part.value("type", "") == "image_url";
  EXPECT_EQ(images, 2);
  EXPECT_THAT(first[0].value("text", ""), HasSubstr("Region <number>: <name>"));
  EXPECT_EQ(received[1].body["messages"].size(), 4u);  // system, regions turn, reply, objects prompt
  EXPECT_THROW(p.NameMarkedRegions(marked, 2), Error);  // once, before the objects stage
}

}  // namespace
}  // namespace spatialpin

#include "spatialpin/reason/vlm_pipeline.h"

#include <deque>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/reason/context_text.h"
#include "spatialpin/reason/prompt_library.h"
#include "spatialpin/reason/scripted_vlm_test.h"
#include "spatialpin/scene/axes_overlay.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using spatialpin::testing::Script;
using spatialpin::testing::ScriptedVlm;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using spatialpin::testing::ErrorOf;

const char* kObjectsReply =
    "Here you go:\n"
    "Object 0: name=coffee mug; color=red; texture=glossy ceramic; location=lower left\n"
    "Object 1: name=book; color=blue; texture=matte paper; location=right\n";
const char* kCanonReply =
    "Visual cues: the table top is seen face-on.\nSpatial data: depth spans only 12 cm.\nConclusion: top-down";
const char* kContextReply = "Context: Obj 0 (coffee mug) stands 25 cm left of Obj 1 (book).";
const char* kAnswerReply = "Reasoning: x of Obj 0 is smaller.\nAnswer: yes";

cv::Mat TestImage() {
  cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(40, 90, 160));
  cv::rectangle(bgr, cv::Rect(5, 20, 12, 14), cv::Scalar(20, 20, 220), cv::FILLED);
  return bgr;
}

SceneObject Obj(int id, const std::string& name, const Eigen::Vector3d& c) {
  SceneObject o;
  o.id = id;
  o.name = name;
  o.ok = true;
  o.world_from_object = Rigid3(Eigen::Quaterniond::Identity(), c);
  o.size_m = {0.1, 0.08, 0.12};
  return o;
}

Scene TestScene() {
  Scene s;
  s.camera = PinholeCamera::FromVerticalFov(60 * M_PI / 180, 64, 48);
  s.world_from_camera = WorldFromCameraForShotAngle(ShotAngle::kHorizontal);
  s.objects = {Obj(0, "coffee mug", {-0.15, 1.0, -0.1}), Obj(1, "book", {0.1, 1.1, -0.05})};
  return s;
}

cv::Mat Decode(const VlmImage& image) {
  EXPECT_EQ(image.mime, "image/png");
  return cv::imdecode(std::vector<unsigned char>(image.bytes.begin(), image.bytes.end()), cv::IMREAD_COLOR);
}

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::vector<std::string> Roles(const std::vector<VlmMessage>& messages) {
  std::vector<std::string> roles;
  for (const VlmMessage& m : messages) roles.push_back(m.role);
  return roles;
}

std::vector<std::size_t> ImageCounts(const std::vector<VlmMessage>& messages) {
  std::vector<std::size_t> counts;
  for (const VlmMessage& m : messages) counts.push_back(m.images.size());
  return counts;
}

ScriptedVlm FullScript() {
  return ScriptedVlm({{"objects", {kObjectsReply}},
                      {"canonicalize", {kCanonReply}},
                      {"context", {kContextReply}},
                      {"answer", {kAnswerReply}}});
}

TEST(VlmPipeline, RunsTheStagesInOrderCarryingTheConversation) {
  const ScriptedVlm vlm = FullScript();
  const cv::Mat image = TestImage();
  const Scene scene = TestScene();
  VlmPipelineOptions options;
  options.temperature = 0.25;
  options.max_tokens = 321;
  VlmPipeline pipeline(vlm, image, options);

  const auto& objects = pipeline.UnderstandObjects();
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "coffee mug");
  EXPECT_EQ(pipeline.Canonicalize({-0.3, 0.5, -0.2}, {0.3, 0.62, 0.2}), ShotAngle::kTopDown);
  EXPECT_EQ(pipeline.UnderstandContext(scene), "Obj 0 (coffee mug) stands 25 cm left of Obj 1 (book).");
  const VlmAnswer answer = pipeline.Ask("Is the mug left of the book?");
  EXPECT_EQ(answer.answer, "yes");
  EXPECT_EQ(answer.reasoning, "x of Obj 0 is smaller.");

  ASSERT_THAT(vlm.Stages(), ElementsAre("objects", "canonicalize", "context", "answer"));
  const auto& req = vlm.Requests();
  for (const VlmRequest& r : req) {
    EXPECT_EQ(r.temperature, 0.25);
    EXPECT_EQ(r.max_tokens, 321);
    EXPECT_EQ(r.messages.front().role, "system");
    EXPECT_EQ(r.messages.front().text, PromptTemplate(kStageSystem));
  }
  // Each request is the previous one plus its reply plus the new prompt.
  EXPECT_THAT(Roles(req[0].messages), ElementsAre("system", "user"));
  EXPECT_THAT(Roles(req[3].messages),
              ElementsAre("system", "user", "assistant", "user", "assistant", "user", "assistant", "user"));
  for (std::size_t i = 1; i < req.size(); ++i) {
    ASSERT_EQ(req[i].messages.size(), req[i - 1].messages.size() + 2);
    for (std::size_t m = 0; m < req[i - 1].messages.size(); ++m) {
      EXPECT_EQ(req[i].messages[m].text, req[i - 1].messages[m].text);
      EXPECT_EQ(req[i].messages[m].images.size(), req[i - 1].messages[m].images.size());
    }
  }
  // The raw replies are the assistant turns.
  EXPECT_EQ(req[3].messages[2].text, kObjectsReply);
  EXPECT_EQ(req[3].messages[4].text, kCanonReply);
  EXPECT_EQ(req[3].messages[6].text, kContextReply);

  // The image with stage 1, the axes image with stage 3, nothing else.
  EXPECT_THAT(ImageCounts(req[3].messages), ElementsAre(0, 1, 0, 0, 0, 1, 0, 0));
  EXPECT_TRUE(SameImage(Decode(req[0].messages[1].images[0]), image));
  EXPECT_TRUE(SameImage(Decode(req[2].messages[5].images[0]), DrawObjectAxes(image, scene)));
  EXPECT_FALSE(SameImage(DrawObjectAxes(image, scene), image));

  // What each prompt carries.
  EXPECT_THAT(req[0].messages[1].text, HasSubstr("64 x 48 pixels"));
  const std::string& canon = req[1].messages[3].text;
  EXPECT_THAT(canon, HasSubstr("Object 0: red coffee mug, glossy ceramic, lower left\n"
                               "Object 1: blue book, matte paper, right"));
  EXPECT_THAT(canon, HasSubstr("60.0 cm x 12.0 cm x 40.0 cm"));
  EXPECT_THAT(canon, HasSubstr("depth: from 50.0 cm to 62.0 cm"));
  EXPECT_THAT(req[2].messages[5].text, HasSubstr(SpatialContextText(scene)));
  EXPECT_THAT(req[2].messages[5].text, HasSubstr("at most 150 words"));
  EXPECT_THAT(req[3].messages[7].text, HasSubstr("Question about this scene: Is the mug left of the book?"));

  EXPECT_EQ(pipeline.History().size(), 7u);
  ASSERT_TRUE(pipeline.Canonicalization());
  EXPECT_EQ(pipeline.Canonicalization()->visual_reasoning, "the table top is seen face-on.");
  EXPECT_THAT(pipeline.Canonicalization()->quoted_lengths_m, ElementsAre(::testing::DoubleNear(0.12, 1e-12)));
}

TEST(VlmPipeline, QuestionsDoNotSeeEachOther) {
  const ScriptedVlm vlm = FullScript();
  VlmPipeline pipeline(vlm, TestImage());
  pipeline.UnderstandObjects();
  pipeline.Canonicalize({-1, 0.5, -1}, {1, 2, 1});
  pipeline.UnderstandContext(TestScene());
  pipeline.Ask("first?");
  pipeline.Ask("second?");
  const auto& req = vlm.Requests();
  ASSERT_EQ(req.size(), 5u);
  ASSERT_EQ(req[4].messages.size(), req[3].messages.size());
  EXPECT_THAT(req[4].messages.back().text, HasSubstr("second?"));
  EXPECT_THAT(req[4].messages.back().text, Not(HasSubstr("first?")));
  for (const VlmMessage& m : req[4].messages) EXPECT_THAT(m.text, Not(HasSubstr("first?")));
}

TEST(VlmPipeline, AnUnreadableReplyIsAskedAgainWithTheParsersComplaint) {
  const ScriptedVlm vlm({{"objects", {kObjectsReply}},
                         {"canonicalize", {"Visual cues: a table.\nConclusion: could be anything", kCanonReply}}});
  VlmPipeline pipeline(vlm, TestImage());
  pipeline.UnderstandObjects();
  EXPECT_EQ(pipeline.Canonicalize({0, 0, 0}, {1, 1, 1}), ShotAngle::kTopDown);
  ASSERT_THAT(vlm.Stages(), ElementsAre("objects", "canonicalize", "canonicalize"));
  // The second request: the first one, its unreadable reply, and the parser's complaint.
  const std::vector<VlmMessage>& again = vlm.Requests()[2].messages;
  ASSERT_THAT(Roles(again), ElementsAre("system", "user", "assistant", "user", "assistant", "user"));
  EXPECT_EQ(again[4].text, "Visual cues: a table.\nConclusion: could be anything");
  EXPECT_THAT(again[5].text, HasSubstr("could not be read: no shot angle concluded"));
  EXPECT_THAT(again[5].text, Not(HasSubstr("reply: \"")));  // the complaint, not the quoted reply
  EXPECT_TRUE(again[5].images.empty());
  // Only the turn that parsed is kept for later stages.
  ASSERT_EQ(pipeline.History().size(), 5u);
  EXPECT_EQ(pipeline.History()[4].text, kCanonReply);
}

TEST(VlmPipeline, AStageFailsAfterItsRepromptsNamingItAndCanBeRetried) {
  const ScriptedVlm vlm({{"objects", {kObjectsReply}},
                         {"canonicalize", {"Conclusion: sideways", "Conclusion: sideways", "Conclusion: maybe",
                                           kCanonReply}}});
  VlmPipeline pipeline(vlm, TestImage());
  pipeline.UnderstandObjects();
  const std::string e = ErrorOf([&] { pipeline.Canonicalize({0, 0, 0}, {1, 1, 1}); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'canonicalize'"));
  EXPECT_THAT(e, HasSubstr("Conclusion: maybe"));  // the last reply
  EXPECT_THAT(e, HasSubstr("(asked 3 times)"));
  EXPECT_EQ(vlm.Requests().size(), 4u);
  EXPECT_EQ(pipeline.History().size(), 3u);
  EXPECT_EQ(pipeline.Canonicalize({0, 0, 0}, {1, 1, 1}), ShotAngle::kTopDown);
}

TEST(VlmPipeline, WithoutRepromptsABadReplyFailsAtOnce) {
  const ScriptedVlm vlm(Script{{"objects", {"I see a nice kitchen.", kObjectsReply}}});
  VlmPipeline pipeline(vlm, TestImage(), {.reprompts = 0});
  const std::string e = ErrorOf([&] { pipeline.UnderstandObjects(); });
  EXPECT_THAT(e, HasSubstr("I see a nice kitchen."));
  EXPECT_THAT(e, Not(HasSubstr("asked")));
  EXPECT_EQ(vlm.Requests().size(), 1u);
}

TEST(VlmPipeline, BadObjectsReplyNamesTheStage) {
  const ScriptedVlm vlm(Script{{"objects", {"I see a nice kitchen."}}});
  VlmPipeline pipeline(vlm, TestImage());
  const std::string e = ErrorOf([&] { pipeline.UnderstandObjects(); });
  EXPECT_THAT(e, HasSubstr("VLM stage 'objects'"));
  EXPECT_THAT(e, HasSubstr("I see a nice kitchen."));
}

TEST(VlmPipeline, StagesRunInOrderOnce) {
  const ScriptedVlm vlm = FullScript();
  VlmPipeline pipeline(vlm, TestImage());
  EXPECT_THAT(ErrorOf([&] { pipeline.Ask("q"); }), HasSubstr("stage 'answer' needs stage 'context'"));
  EXPECT_THAT(ErrorOf([&] { pipeline.Canonicalize({0, 0, 0}, {1, 1, 1}); }), HasSubstr("right after stage 'objects'"));
  pipeline.UnderstandObjects();
  EXPECT_THAT(ErrorOf([&] { pipeline.UnderstandObjects(); }), HasSubstr("stage 'objects'"));
  pipeline.UnderstandContext(TestScene());  // canonicalization left out
  EXPECT_THAT(ErrorOf([&] { pipeline.Canonicalize({0, 0, 0}, {1, 1, 1}); }), HasSubstr("stage 'canonicalize'"));
  EXPECT_THAT(ErrorOf([&] { pipeline.UnderstandContext(TestScene()); }), HasSubstr("stage 'context'"));
  EXPECT_THAT(vlm.Stages(), ElementsAre("objects", "context"));
}

TEST(VlmPipeline, AskOnASavedSceneNeedsOnlyTheContextStage) {
  const ScriptedVlm vlm = FullScript();
  VlmPipeline pipeline(vlm, TestImage());
  pipeline.UnderstandContext(TestScene());
  EXPECT_EQ(pipeline.Ask("q").answer, "yes");
  EXPECT_THAT(vlm.Stages(), ElementsAre("context", "answer"));
  EXPECT_THAT(ImageCounts(vlm.Requests()[1].messages), ElementsAre(0, 1, 0, 0));
}

TEST(VlmPipeline, TaskStagesAskForTheObjectsAndSizesAfterTheContext) {
  const ScriptedVlm vlm({{"context", {kContextReply}},
                         {"tasks", {"Task name: Mug on book\nManipulating object: 0\nInteracting object: 1\n"
                                    "Description: Put the mug on the book.\n\nTask name: Spin mug\n"
                                    "Manipulating object: 0\nInteracting object: 0\nDescription: Turn it."}},
                         {"motion", {"1. translate_tar_obj: Move Manipulating Object [0] to [0, 0, 12] cm relative to "
                                     "Target Object [1]'s local [x, y, z] axes."}},
                         {"grasp", {"Reasoning: a rigid mug.\nGrip: normal\nGrasp height: 0.4\nDrop height: 1 cm"}}});
  VlmPipeline pipeline(vlm, TestImage());
  const Scene scene = TestScene();
  EXPECT_THAT(ErrorOf([&] { pipeline.ProposeTasks(scene, 0); }), HasSubstr("stage 'tasks' needs stage 'context'"));
  pipeline.UnderstandContext(scene);
  const TasksReply tasks = pipeline.ProposeTasks(scene, 0);
  ASSERT_EQ(tasks.tasks.size(), 2u);
  EXPECT_EQ(tasks.tasks[0].interacting, 1);
  const std::string plan = pipeline.PlanMotion(scene, tasks.tasks[0]);
  EXPECT_THAT(plan, HasSubstr("translate_tar_obj"));
  EXPECT_NEAR(pipeline.ReasonGrasp(scene, 0, 1).grasp_height_fraction, 0.4, 1e-12);
  const auto& req = vlm.Requests();
  ASSERT_EQ(req.size(), 4u);
  // Each sees the context conversation and its own prompt only.
  for (size_t i = 1; i < 4; ++i) EXPECT_EQ(req[i].messages.size(), 4u) << i;
  const std::string& ask_tasks = req[1].messages.back().text;
  EXPECT_THAT(ask_tasks, HasSubstr("Object 0: coffee mug"));
  EXPECT_THAT(ask_tasks, HasSubstr("Object 1: book"));
  EXPECT_THAT(ask_tasks, HasSubstr("three tasks"));
  EXPECT_THAT(req[2].messages.back().text, HasSubstr("Task: Mug on book"));
  EXPECT_THAT(req[2].messages.back().text, HasSubstr("interacting object: 1 (book)"));
  EXPECT_THAT(req[3].messages.back().text, HasSubstr("10.0 x 8.0 x 12.0 cm"));
  EXPECT_THAT(ErrorOf([&] { pipeline.ProposeTasks(scene, 7); }), HasSubstr("object 7 is not a reconstructed object"));
}

TEST(VlmPipeline, ALoneObjectGetsOneTaskOnItsOwn) {
  const ScriptedVlm vlm({{"context", {kContextReply}},
                         {"tasks", {"Task name: Spin\nManipulating object: 0\nInteracting object: 0\nDescription: x"}}});
  VlmPipeline pipeline(vlm, TestImage());
  Scene scene = TestScene();
  scene.objects[1].ok = false;
  pipeline.UnderstandContext(scene);
  pipeline.ProposeTasks(scene, 0);
  EXPECT_THAT(vlm.Requests().back().messages.back().text, HasSubstr("only object, so propose one task"));
  EXPECT_THAT(vlm.Requests().back().messages.back().text, Not(HasSubstr("Object 1: book")));
}

TEST(VlmPipeline, No2dTakesTheFramesNamesAndSendsTheImageWithCanonicalization) {
  const ScriptedVlm vlm = FullScript();
  VlmPipelineOptions options;
  options.ablation = Ablation::kNo2d;
  VlmPipeline pipeline(vlm, TestImage(), options);
  EXPECT_THAT(ErrorOf([&] { pipeline.UnderstandObjects({}); }), HasSubstr("no-2d"));
  const auto& objects = pipeline.UnderstandObjects({{4, "mug", "a red mug", std::nullopt}, {7, "book", "", std::nullopt}});
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].index, 4);
  EXPECT_EQ(SegmentDescription(objects[0], pipeline.Switches()), "mug");
  EXPECT_TRUE(vlm.Requests().empty());
  pipeline.Canonicalize({0, 0, 0}, {1, 1, 1});
  ASSERT_THAT(vlm.Stages(), ElementsAre("canonicalize"));
  const VlmRequest& r = vlm.Requests()[0];
  EXPECT_THAT(ImageCounts(r.messages), ElementsAre(0, 1));
  EXPECT_TRUE(SameImage(Decode(r.messages[1].images[0]), TestImage()));
  EXPECT_THAT(r.messages[1].text, HasSubstr("Object 4: mug\nObject 7: book\n"));
}

TEST(VlmPipeline, NoCoarseAndNo3dSkipCanonicalizationWithAHorizontalFrame) {
  for (Ablation a : {Ablation::kNoCoarse, Ablation::kNo3d}) {
    const ScriptedVlm vlm = FullScript();
    VlmPipelineOptions options;
    options.ablation = a;
    VlmPipeline pipeline(vlm, TestImage(), options);
    pipeline.UnderstandObjects();
    EXPECT_EQ(pipeline.Canonicalize({0, 0, 0}, {1, 1, 1}), ShotAngle::kHorizontal);
    EXPECT_FALSE(pipeline.Canonicalization());
    pipeline.UnderstandContext(TestScene());
    pipeline.Ask("q");
    EXPECT_THAT(vlm.Stages(), ElementsAre("objects", "context", "answer")) << ToString(a);
    EXPECT_THAT(Roles(vlm.Requests()[2].messages), ElementsAre("system", "user", "assistant", "user", "assistant", "user"));
  }
}

TEST(VlmPipeline, VlmFailuresPassThrough) {
  const ScriptedVlm vlm(Script{});
  VlmPipeline pipeline(vlm, TestImage());
  EXPECT_THAT(ErrorOf([&] { pipeline.UnderstandObjects(); }), HasSubstr("no reply left for stage 'objects'"));
  EXPECT_EQ(pipeline.History().size(), 1u);
}

TEST(VlmPipeline, RejectsAnUnusableImage) {
  const ScriptedVlm vlm(Script{});
  EXPECT_THAT(ErrorOf([&] { VlmPipeline(vlm, cv::Mat()); }), HasSubstr("CV_8UC3"));
  EXPECT_THAT(ErrorOf([&] { VlmPipeline(vlm, cv::Mat::zeros(4, 4, CV_8U)); }), HasSubstr("CV_8UC3"));
}

TEST(SegmentPrompts, DescriptionsFromTheObjectsStage) {
  const VlmObject mug{3, "coffee mug", "red", "glossy ceramic", "lower left", ""};
  const AblationSwitches full = SwitchesFor(Ablation::kNone);
  EXPECT_EQ(SegmentDescription(mug, full), "red coffee mug, glossy ceramic, lower left");
  EXPECT_EQ(SegmentDescription({0, "box", "", "", "top", ""}, full), "box, top");
  EXPECT_EQ(SegmentDescription({0, "Red mug", "", "", "", "Red mug; glossy; bottom left"}, full),
            "Red mug; glossy; bottom left");
  EXPECT_EQ(SegmentDescription(mug, SwitchesFor(Ablation::kNo2d)), "coffee mug");
  const SegmentPrompt p = SegmentPromptFor(mug, full);
  EXPECT_EQ(p.object_id, 3);
  EXPECT_EQ(p.description, "red coffee mug, glossy ceramic, lower left");
  EXPECT_FALSE(p.box);
  const std::vector<FrameObject> frame = FrameObjectsFrom({mug}, full);
  ASSERT_EQ(frame.size(), 1u);
  EXPECT_EQ(frame[0].id, 3);
  EXPECT_EQ(frame[0].name, "coffee mug");
  EXPECT_EQ(frame[0].description, "red coffee mug, glossy ceramic, lower left");
}

}  // namespace
}  // namespace spatialpin

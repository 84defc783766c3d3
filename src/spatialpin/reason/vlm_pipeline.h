#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/models/vlm.h"
#include "spatialpin/reason/ablation.h"
#include "spatialpin/reason/reply_parsers.h"
#include "spatialpin/reason/task_replies.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

struct VlmPipelineOptions {
  Ablation ablation = Ablation::kNone;
  double temperature = 0;
  int max_tokens = 1024;
  int context_max_words = 150;  // length asked of the context paragraph
  // A reply the stage's parser rejects is answered with the parser's
  // complaint and asked again, at most this many times.
  int reprompts = 2;
};

// The paper's progressive prompting as one conversation with a VLM:
//   1 UnderstandObjects   "objects"       the image -> objects with colour, texture, 2D location
//   2 Canonicalize        "canonicalize"  scene size and extents -> shot angle
//   3 UnderstandContext   "context"       spatial-context text + axes image -> context paragraph
//   4 Ask                 "answer"        a question -> the answer
// and, after the context stage like Ask, the robot-task stages:
//     ProposeTasks        "tasks"         one manipulating object -> its tasks
//     PlanMotion          "motion"        one task -> its motion-plan text
//     ReasonGrasp         "grasp"         pick and stack -> grip, grasp and drop height
// Each request holds the system prompt, then every earlier stage's prompt and
// raw reply (user and assistant turns), then the new prompt. The input image
// goes with the first stage sent (objects, or canonicalize when the objects
// stage is ablated); the axes image with the context stage. A reply that
// does not parse is followed by the parser's complaint and the request is
// asked again (VlmPipelineOptions::reprompts); only the turn that parsed is
// kept in the history. Stages run in
// this order, each at most once; a stage may be left out (Ask on a saved
// scene needs only UnderstandContext), but never run after a later one, and
// Ask needs UnderstandContext. Ablated stages send nothing. Errors are
// spatialpin::Error naming the stage: a misordered call, a reply the stage's
// parser rejects (with the reply), or the Vlm's own failure.
class VlmPipeline {
 public:
  // `bgr`: the input image, CV_8UC3 (sent as PNG). `vlm` must outlive this.
  VlmPipeline(const Vlm& vlm, const cv::Mat& bgr, const VlmPipelineOptions& options = {});

  // A conversation saved after its context stage (History() and Context(),
  // see vlm_conversation.h), resumed so later stages (Ask, the task stages)
  // see every earlier turn as they were sent, without sending them again.
  // Throws naming `what` unless the history is system, then user/assistant
  // pairs, the last pair the context stage's.
  static VlmPipeline Resume(const Vlm& vlm, const cv::Mat& bgr, const VlmPipelineOptions& options,
                            std::vector<VlmMessage> history, std::string context, const std::string& what);

  // Stage 0, only for objects found without boxes (set-of-marks prompting,
  // "regions"): `marked` is the image with each region outlined and numbered
  // 0..count-1 (DrawNumberedMarks). Returns the VLM's short name for each
  // number, in order; a number the reply leaves out is "object <n>". Before
  // stage 1, at most once; the marked image goes with it.
  std::vector<std::string> NameMarkedRegions(const cv::Mat& marked, int count);

  // Stage 1. With object understanding ablated (no-2d) nothing is sent and
  // the objects are `known` (id -> index, name only); that list must then be
  // non-empty. Otherwise `known` is unused.
  const std::vector<VlmObject>& UnderstandObjects(const std::vector<FrameObject>& known = {});

  // Stage 2, after stage 1. The scene's per-axis extent in metres as a level
  // camera sees it (EstimateCoarseScene with shot_angle = kHorizontal: x
  // right, y = depth, z up). Returns the shot angle for
  // ReconstructOptions::coarse.shot_angle: the VLM's conclusion, or
  // kHorizontal without asking when canonicalization is ablated.
  ShotAngle Canonicalize(const Eigen::Vector3d& scene_min_m, const Eigen::Vector3d& scene_max_m);

  // Stage 3: sends SpatialContextText(scene) and DrawObjectAxes(image, scene);
  // the image must have the scene camera's size. Returns the context paragraph.
  const std::string& UnderstandContext(const Scene& scene);

  // Stage 4: one question with the conversation so far. Questions do not see
  // each other (the answer is not added to the history), so each answer, and
  // each cassette entry, depends only on its own question.
  VlmAnswer Ask(const std::string& question) const;

  // Tasks for `object` (an ok object of `scene`): two interacting with other
  // objects and one with it alone when the scene has other ok objects, else
  // one with it alone. Like Ask, each of these requests sees the
  // conversation up to the context stage and nothing of the others.
  TasksReply ProposeTasks(const Scene& scene, int object) const;
  // The model's motion plan for `task`, as text for ParseMotionPlanText.
  // `check` (the planner's parser and validation) throws spatialpin::Error
  // for a plan it cannot use; that complaint is re-asked like a parser's.
  std::string PlanMotion(const Scene& scene, const ProposedTask& task,
                         const std::function<void(const std::string&)>& check = {}) const;
  // Grip, grasp height and drop height for stacking `pick` on `onto`.
  GraspReply ReasonGrasp(const Scene& scene, int pick, int onto) const;

  const AblationSwitches& Switches() const { return switches_; }
  const std::vector<VlmObject>& Objects() const { return objects_; }
  // The parsed canonicalization reply; nullopt when not asked (yet, or ablated).
  const std::optional<CanonicalizeReply>& Canonicalization() const { return canonicalization_; }
  const std::string& Context() const { return context_; }
  // The conversation so far: system, then user/assistant turns of each stage sent.
  const std::vector<VlmMessage>& History() const { return history_; }

 private:
  enum Step { kStart, kObjectsDone, kCanonicalizeDone, kContextDone };
  void CheckCanRun(Step done, const char* stage) const;
  // A user turn; the input image goes first in it when no image was sent yet.
  VlmMessage UserTurn(std::string text, std::vector<VlmImage> images) const;
  // The history plus `user`, sent as `stage`; returns the reply that `parse`
  // read and what it read. A ReplyError from `parse` is answered with its
  // complaint and the request is sent again, up to options_.reprompts times.
  template <class Parse>
  auto SendParsed(std::string_view stage, const VlmMessage& user, const Parse& parse) const;
  // A request after the context stage that is not kept in the history.
  template <class Parse>
  auto SendAfterContext(std::string_view stage, std::string prompt, const Parse& parse) const;
  // Keeps a stage's turns once its reply parsed.
  void Record(Step done, VlmMessage user, std::string reply);

  const Vlm& vlm_;
  cv::Mat bgr_;
  VlmPipelineOptions options_;
  AblationSwitches switches_;
  Step step_ = kStart;
  bool image_sent_ = false;
  bool regions_named_ = false;
  std::vector<VlmMessage> history_;
  std::vector<VlmObject> objects_;
  std::optional<CanonicalizeReply> canonicalization_;
  std::string context_;
};

// The segmenter's text for one object: "red coffee mug, glossy ceramic,
// lower left" (colour before the name, then texture and location, empty parts
// left out; the model's free-text description when it gave no fields), or the
// name alone when object understanding is ablated.
std::string SegmentDescription(const VlmObject& object, const AblationSwitches& switches);

// A segmenter prompt for the object: object_id = its index, the description
// above; the caller adds box, depth, camera and plane when it has them.
SegmentPrompt SegmentPromptFor(const VlmObject& object, const AblationSwitches& switches);

// The objects as a frame's objects.json entries (id = index, name, the
// description above, no box), for frames that list no objects themselves.
std::vector<FrameObject> FrameObjectsFrom(const std::vector<VlmObject>& objects, const AblationSwitches& switches);

}  // namespace spatialpin

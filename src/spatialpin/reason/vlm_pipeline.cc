#include "spatialpin/reason/vlm_pipeline.h"

#include <functional>

#include <fmt/format.h>

#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/reason/prompt_library.h"
#include "spatialpin/reason/reply_text.h"
#include "spatialpin/reason/vlm_send.h"
#include "spatialpin/reason/region_names.h"
#include "spatialpin/scene/axes_overlay.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin {

namespace {


std::string ObjectList(const std::vector<VlmObject>& objects, const AblationSwitches& switches) {
  std::string text;
  for (const VlmObject& o : objects) text += fmt::format("Object {}: {}\n", o.index, SegmentDescription(o, switches));
  if (!text.empty()) text.pop_back();
  return text;
}


const SceneObject& OkObject(const Scene& scene, int id, std::string_view stage) {
  const SceneObject* o = scene.Find(id);
  if (!o || !o->ok) throw Error(fmt::format("VLM stage '{}': object {} is not a reconstructed object of the scene", stage, id));
  return *o;
}

}  // namespace

VlmPipeline::VlmPipeline(const Vlm& vlm, const cv::Mat& bgr, const VlmPipelineOptions& options)
    : vlm_(vlm), bgr_(bgr), options_(options), switches_(SwitchesFor(options.ablation)) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("VLM pipeline: the image must be a non-empty CV_8UC3 BGR image");
  history_.push_back({"system", std::string(PromptTemplate(kStageSystem)), {}});
}

VlmPipeline VlmPipeline::Resume(const Vlm& vlm, const cv::Mat& bgr, const VlmPipelineOptions& options,
                                 std::vector<VlmMessage> history, std::string context, const std::string& what) {
  VlmPipeline p(vlm, bgr, options);
  bool pairs = history.size() >= 3 && history.size() % 2 == 1 && history[0].role == "system";
  for (size_t i = 1; pairs && i < history.size(); ++i) pairs = history[i].role == (i % 2 ? "user" : "assistant");
  if (!pairs || context.empty())
    throw Error(fmt::format("{}: not a conversation saved after its context stage (system, then user and assistant "
                            "turns, and the context paragraph)",
                            what));
  for (const VlmMessage& m : history) p.image_sent_ = p.image_sent_ || !m.images.empty();
  p.history_ = std::move(history);
  p.context_ = std::move(context);
  p.step_ = kContextDone;
  return p;
}

void VlmPipeline::CheckCanRun(Step done, const char* stage) const {
  if (step_ >= done)
    throw Error(fmt::format("VLM pipeline: stage '{}' cannot run now: it already ran, or a later stage did", stage));
}

VlmMessage VlmPipeline::UserTurn(std::string text, std::vector<VlmImage> images) const {
  if (!image_sent_) images.insert(images.begin(), EncodeVlmImage(bgr_));
  return {"user", std::move(text), std::move(images)};
}

template <class Parse>
auto VlmPipeline::SendParsed(std::string_view stage, const VlmMessage& user, const Parse& parse) const {
  VlmRequest request;
  request.stage = std::string(stage);
  request.messages = history_;
  request.messages.push_back(user);
  request.temperature = options_.temperature;
  request.max_tokens = options_.max_tokens;
  return spatialpin::SendParsed(vlm_, std::move(request), options_.reprompts, parse);
}

void VlmPipeline::Record(Step done, VlmMessage user, std::string reply) {
  image_sent_ = image_sent_ || !user.images.empty();
  history_.push_back(std::move(user));
  history_.push_back({"assistant", std::move(reply), {}});
  step_ = done;
}

std::vector<std::string> VlmPipeline::NameMarkedRegions(const cv::Mat& marked, int count) {
  if (step_ != kStart || regions_named_)
    throw Error("VLM pipeline: stage 'regions' cannot run now: it already ran, or a later stage did");
  if (count < 1) throw Error("VLM stage 'regions': there are no regions to name");
  VlmMessage user = UserTurn(FillPrompt(kStageRegions, {{"count", std::to_string(count)},
                                                        {"last", std::to_string(count - 1)}}),
                             {EncodeVlmImage(marked)});
  auto [reply, names] = SendParsed(kStageRegions, user, [count](const std::string& r) {
    return ParseRegionNamesReply(r, count);
  });
  image_sent_ = true;
  history_.push_back(std::move(user));
  history_.push_back({"assistant", std::move(reply), {}});
  regions_named_ = true;
  return names;
}

const std::vector<VlmObject>& VlmPipeline::UnderstandObjects(const std::vector<FrameObject>& known) {
  CheckCanRun(kObjectsDone, "objects");
  if (!switches_.object_understanding) {
    if (known.empty())
      throw Error("VLM stage 'objects' is ablated (no-2d): the frame must name its objects (objects.json)");
    for (const FrameObject& f : known) objects_.push_back({f.id, f.name, "", "", ""});
    step_ = kObjectsDone;
    return objects_;
  }
  VlmMessage user = UserTurn(
      FillPrompt(kStageObjects, {{"width", std::to_string(bgr_.cols)}, {"height", std::to_string(bgr_.rows)}}), {});
  auto [reply, objects] = SendParsed(kStageObjects, user, ParseObjectsReply);
  objects_ = std::move(objects);
  Record(kObjectsDone, std::move(user), std::move(reply));
  return objects_;
}

ShotAngle VlmPipeline::Canonicalize(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  if (step_ != kObjectsDone)
    throw Error("VLM pipeline: stage 'canonicalize' runs once, right after stage 'objects'");
  if (!switches_.canonicalization) {
    step_ = kCanonicalizeDone;
    return ShotAngle::kHorizontal;
  }
  const Eigen::Vector3d size = hi - lo;
  const std::string extent = fmt::format(
      "width: from {} to {}\ndepth: from {} to {}\nheight: from {} to {}", FormatCm(lo.x()), FormatCm(hi.x()), FormatCm(lo.y()),
      FormatCm(hi.y()), FormatCm(lo.z()), FormatCm(hi.z()));
  VlmMessage user = UserTurn(
      FillPrompt(kStageCanonicalize,
                 {{"objects", ObjectList(objects_, switches_)},
                  {"scene_size", fmt::format("{} x {} x {}", FormatCm(size.x()), FormatCm(size.y()), FormatCm(size.z()))},
                  {"scene_extent", extent}}),
      {});
  auto [reply, canonicalization] = SendParsed(kStageCanonicalize, user, ParseCanonicalizeReply);
  canonicalization_ = std::move(canonicalization);
  Record(kCanonicalizeDone, std::move(user), std::move(reply));
  return canonicalization_->angle;
}

const std::string& VlmPipeline::UnderstandContext(const Scene& scene) {
  CheckCanRun(kContextDone, "context");
  const std::string prompt = FillPrompt(kStageContext, {{"context", SpatialContextText(scene)},
                                                        {"max_words", std::to_string(options_.context_max_words)}});
  // The axes image is the input image drawn over, so it stands in for it.
  VlmMessage user{"user", prompt, {EncodeVlmImage(DrawObjectAxes(bgr_, scene))}};
  auto [reply, context] = SendParsed(kStageContext, user, ParseContextReply);
  context_ = std::move(context);
  Record(kContextDone, std::move(user), std::move(reply));
  return context_;
}

template <class Parse>
auto VlmPipeline::SendAfterContext(std::string_view stage, std::string prompt, const Parse& parse) const {
  if (step_ != kContextDone) throw Error(fmt::format("VLM pipeline: stage '{}' needs stage 'context' first", stage));
  return SendParsed(stage, {"user", std::move(prompt), {}}, parse).second;
}

VlmAnswer VlmPipeline::Ask(const std::string& question) const {
  return SendAfterContext(kStageAnswer, FillPrompt(kStageAnswer, {{"question", question}}), ParseAnswerReply);
}

TasksReply VlmPipeline::ProposeTasks(const Scene& scene, int object) const {
  const SceneObject& manipulating = OkObject(scene, object, kStageTasks);
  std::string objects;
  int others = 0;
  for (const SceneObject& o : scene.objects) {
    if (!o.ok) continue;
    objects += fmt::format("Object {}: {}\n", o.id, o.name);
    others += o.id != object;
  }
  objects.pop_back();
  const std::string mix =
      others > 0 ? fmt::format("Propose three tasks: two in which object {0} interacts with one of the other objects "
                               "(moving to it, or moving to it and turning), and one in which object {0} only turns.",
                               object)
                 : fmt::format("It is the only object, so propose one task with object {} alone (turning it).", object);
  const std::string prompt = FillPrompt(kStageTasks, {{"objects", objects},
                                                      {"object", std::to_string(object)},
                                                      {"object_name", manipulating.name},
                                                      {"task_mix", mix}});
  return SendAfterContext(kStageTasks, prompt, [object](const std::string& r) { return ParseTasksReply(r, object); });
}

std::string VlmPipeline::PlanMotion(const Scene& scene, const ProposedTask& task,
                                    const std::function<void(const std::string&)>& check) const {
  const SceneObject& manipulating = OkObject(scene, task.manipulating, kStageMotion);
  const SceneObject& target = OkObject(scene, task.interacting, kStageMotion);
  // The plan's parser lives with the planner; its complaint is re-asked like any parser's.
  const auto checked = [&check](const std::string& reply) {
    try {
      if (check) check(reply);
    } catch (const reply::ReplyError&) {
      throw;
    } catch (const Error& e) {
      throw reply::ReplyError(fmt::format("VLM stage 'motion': {}", e.what()), e.what());
    }
    return reply;
  };
  return SendAfterContext(kStageMotion,
                          FillPrompt(kStageMotion, {{"task_name", task.name},
                                                    {"description", task.description},
                                                    {"object", std::to_string(manipulating.id)},
                                                    {"object_name", manipulating.name},
                                                    {"target", std::to_string(target.id)},
                                                    {"target_name", target.name}}),
                          checked);
}

GraspReply VlmPipeline::ReasonGrasp(const Scene& scene, int pick, int onto) const {
  const SceneObject& p = OkObject(scene, pick, kStageGrasp);
  const SceneObject& o = OkObject(scene, onto, kStageGrasp);
  auto size = [](const SceneObject& x) {
    return fmt::format("{} x {} x {} cm (width x depth x height)", FormatFixed(kCmPerM * x.size_m.x(), 1),
                       FormatFixed(kCmPerM * x.size_m.y(), 1), FormatFixed(kCmPerM * x.size_m.z(), 1));
  };
  return SendAfterContext(kStageGrasp,
                          FillPrompt(kStageGrasp, {{"pick", std::to_string(p.id)},
                                                   {"pick_name", p.name},
                                                   {"pick_size", size(p)},
                                                   {"onto", std::to_string(o.id)},
                                                   {"onto_name", o.name},
                                                   {"onto_size", size(o)}}),
                          ParseGraspReply);
}

std::string SegmentDescription(const VlmObject& o, const AblationSwitches& switches) {
  if (!switches.object_understanding) return o.name;
  if (!o.description.empty()) return o.description;
  std::string text = o.color.empty() ? o.name : o.color + " " + o.name;
  for (const std::string* part : {&o.texture, &o.location})
    if (!part->empty()) text += ", " + *part;
  return text;
}

SegmentPrompt SegmentPromptFor(const VlmObject& o, const AblationSwitches& switches) {
  SegmentPrompt p;
  p.object_id = o.index;
  p.description = SegmentDescription(o, switches);
  return p;
}

std::vector<FrameObject> FrameObjectsFrom(const std::vector<VlmObject>& objects, const AblationSwitches& switches) {
  std::vector<FrameObject> out;
  for (const VlmObject& o : objects) out.push_back({o.index, o.name, SegmentDescription(o, switches), std::nullopt});
  return out;
}

}  // namespace spatialpin

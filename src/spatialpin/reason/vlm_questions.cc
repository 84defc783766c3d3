#include "spatialpin/reason/vlm_questions.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/reason/prompt_library.h"
#include "spatialpin/reason/vlm_send.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin {
namespace {


std::string DegText(double rad) { return FormatFixed(kRadToDeg * rad, 1) + " deg"; }

VlmAnswer Send(const Vlm& vlm, std::string_view stage, std::string prompt, const std::vector<cv::Mat>& images,
               const VlmPipelineOptions& options) {
  VlmRequest request;
  request.stage = std::string(stage);
  request.temperature = options.temperature;
  request.max_tokens = options.max_tokens;
  VlmMessage user{"user", std::move(prompt), {}};
  for (const cv::Mat& bgr : images) {
    if (bgr.empty() || bgr.type() != CV_8UC3)
      throw Error(fmt::format("VLM stage '{}': an image is empty or not 8-bit BGR", stage));
    user.images.push_back(EncodeVlmImage(bgr));
  }
  request.messages = {{"system", std::string(PromptTemplate(kStageSystem)), {}}, std::move(user)};
  return SendParsed(vlm, std::move(request), options.reprompts, ParseAnswerReply).second;
}

}  // namespace

VlmAnswer AskImageOnly(const Vlm& vlm, const std::vector<cv::Mat>& bgr_images, const std::string& question,
                       const VlmPipelineOptions& options) {
  if (bgr_images.size() != 1 && bgr_images.size() != 2)
    throw Error("VLM stage 'answer_image_only': expected one image, or two (before and after)");
  const std::string images =
      bgr_images.size() == 1
          ? "The attached image shows a scene."
          : "The two attached images show the same scene before (the first image) and after (the second image) a "
            "change: objects may have moved, turned or tilted, and the camera may have moved between the two shots.";
  return Send(vlm, kStageAnswerImageOnly, FillPrompt(kStageAnswerImageOnly, {{"images", images}, {"question", question}}),
              bgr_images, options);
}

VlmAnswer AskAboutChange(const Vlm& vlm, const cv::Mat& bgr_a, const Scene& a, const cv::Mat& bgr_b, const Scene& b,
                         const SceneChange& change, const std::string& question, const VlmPipelineOptions& options) {
  return Send(vlm, kStageAnswerChange,
              FillPrompt(kStageAnswerChange, {{"context_a", SpatialContextText(a)},
                                              {"context_b", SpatialContextText(b)},
                                              {"change", ChangeContextText(change)},
                                              {"question", question}}),
              {bgr_a, bgr_b}, options);
}

std::string ChangeContextText(const SceneChange& change) {
  const CameraChange& cam = change.camera;
  std::string text;
  if (cam.source == "static-objects")
    text = fmt::format(
        "The camera moved {} (x {}, y {}, z {}) and turned {} {} seen from above; it looks {} below the horizon in "
        "the first image and {} in the second. (From {} objects that stayed put.)\n",
        FormatCm(cam.translation_m.norm()), FormatCm(cam.translation_m.x()), FormatCm(cam.translation_m.y()), FormatCm(cam.translation_m.z()),
        DegText(std::abs(cam.yaw_rad)), cam.yaw_rad >= 0 ? "counter-clockwise" : "clockwise", DegText(cam.pitch_a_rad),
        DegText(cam.pitch_b_rad), cam.static_objects);
  else
    text = fmt::format(
        "Too few objects stayed put to measure how the camera moved sideways or turned; from the support planes it "
        "looks {} below the horizon in the first image and {} in the second.\n",
        DegText(cam.pitch_a_rad), DegText(cam.pitch_b_rad));
  for (const ObjectChange& o : change.objects)
    text += fmt::format("Obj {} ({}) in the first image is Obj {} in the second.\n", o.id_a, o.name, o.id_b);
  for (const int id : change.association.disappeared)
    text += fmt::format("Obj {} ({}) of the first image is not in the second.\n", id, change.names_a.at(id));
  for (const int id : change.association.appeared)
    text += fmt::format("Obj {} ({}) of the second image is not in the first.\n", id, change.names_b.at(id));
  text.pop_back();
  return text;
}

}  // namespace spatialpin

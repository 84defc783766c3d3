#include "spatialpin/eval/vqa/pipeline_answerers.h"

#include <fmt/format.h>

#include "spatialpin/image/image_io.h"
#include "spatialpin/reason/scene_compare.h"
#include "spatialpin/reason/vlm_questions.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/error.h"

namespace spatialpin::vqa {

namespace fs = std::filesystem;

Scene PipelineScenes::operator()(const fs::path& frame) {
  SceneResult r = pipeline_.LoadOrReconstruct(frame);
  if (r.conversation) {
    auto c = std::make_unique<Conversation>();
    c->pipeline = r.conversation;
    const std::lock_guard lock(mutex_);
    conversations_[frame] = std::move(c);
  }
  return std::move(r.scene);
}

cv::Mat PipelineScenes::FrameImage(const fs::path& frame, const Scene& scene) {
  fs::path image = FindFrameImage(frame);
  if (image.empty() && !scene.frame_dir.empty()) image = FindFrameImage(scene.frame_dir);
  if (image.empty()) throw Error(fmt::format("{}: no input image (rgb.png or rgb.jpg) to show the VLM", frame.string()));
  return ReadRgb(image);
}

Answerer PipelineScenes::Named(const std::string& name) {
  if (name == "geometric") return AnswerFromGeometry;
  if (name == "vlm-only") {
    if (!baseline_vlm_) throw Error("answerer 'vlm-only': no VLM to ask (give the VLM options)");
    return [this](const BenchQuestion& q, const std::vector<const Scene*>& scenes) {
      std::vector<cv::Mat> images;
      for (size_t i = 0; i < q.frames.size(); ++i) images.push_back(FrameImage(q.frames[i], *scenes[i]));
      return AskImageOnly(*baseline_vlm_, images, q.question, pipeline_.VlmConversationOptions()).answer;
    };
  }
  if (name != "vlm") throw Error(fmt::format("answerer '{}': expected geometric, vlm or vlm-only", name));
  if (pipeline_.vlm() == nullptr) throw Error("answerer 'vlm': the pipeline has no VLM (give it the VLM options)");
  return [this](const BenchQuestion& q, const std::vector<const Scene*>& scenes) {
    if (q.frames.size() == 2) {
      const SceneChange change = CompareScenes(*scenes[0], *scenes[1]);
      return AskAboutChange(*pipeline_.vlm(), FrameImage(q.frames[0], *scenes[0]), *scenes[0],
                            FrameImage(q.frames[1], *scenes[1]), *scenes[1], change, q.question,
                            pipeline_.VlmConversationOptions())
          .answer;
    }
    Conversation* c = nullptr;
    {
      const std::lock_guard lock(mutex_);
      const auto it = conversations_.find(q.frames[0]);
      // A scene folder read from disk has no conversation to ask.
      if (it == conversations_.end())
        throw Error(fmt::format("{}: {} has no VLM conversation (read from a scene folder?)", q.id,
                                q.frames[0].string()));
      c = it->second.get();
    }
    const std::lock_guard lock(c->mutex);
    return c->pipeline->Ask(q.question).answer;
  };
}

}  // namespace spatialpin::vqa

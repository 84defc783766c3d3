#include "spatialpin/eval/vqa/pipeline_answerers.h"

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin::vqa {

Scene PipelineScenes::operator()(const std::filesystem::path& frame) {
  SceneResult r = pipeline_.LoadOrReconstruct(frame);
  if (r.conversation) {
    auto c = std::make_unique<Conversation>();
    c->pipeline = r.conversation;
    const std::lock_guard lock(mutex_);
    conversations_[frame] = std::move(c);
  }
  return std::move(r.scene);
}

Answerer PipelineScenes::Named(const std::string& name) {
  if (name == "geometric") return AnswerFromGeometry;
  if (name != "vlm") throw Error(fmt::format("answerer '{}': expected geometric or vlm", name));
  if (pipeline_.vlm() == nullptr) throw Error("answerer 'vlm': the pipeline has no VLM (give it the VLM options)");
  return [this](const BenchQuestion& q, const std::vector<const Scene*>&) {
    if (q.frames.size() != 1) throw Error(q.id + ": two-image questions go to the geometric answerer");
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

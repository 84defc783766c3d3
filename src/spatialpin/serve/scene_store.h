#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>

#include "spatialpin/reason/vlm_pipeline.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin::serve {

// A scene the server made, with what came with it.
struct ServedScene {
  Scene scene;
  std::string vlm_context;  // the VLM's context paragraph; "" without a VLM
  // The VLM conversation after its context stage, for /v1/ask's "vlm"
  // answerer; null without a VLM. Ask() is const: requests share it.
  std::shared_ptr<const VlmPipeline> conversation;
};

// The server's scenes, by id, at most `capacity` of them: adding one past
// that drops the least recently used. Ids are 128 random bits, so a client
// reaches only the scenes whose ids it was given. Scenes are shared
// read-only, so a request keeps its scene even when it is dropped meanwhile.
// Thread-safe.
class SceneStore {
 public:
  explicit SceneStore(size_t capacity);

  std::string Add(std::shared_ptr<const ServedScene> scene);
  std::shared_ptr<const ServedScene> Find(const std::string& id);  // nullptr when unknown or dropped; marks it used
  size_t Size() const;
  size_t Capacity() const { return capacity_; }

 private:
  using Entry = std::pair<std::string, std::shared_ptr<const ServedScene>>;
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::list<Entry> entries_;  // most recently used first
  std::unordered_map<std::string, std::list<Entry>::iterator> by_id_;
};

}  // namespace spatialpin::serve

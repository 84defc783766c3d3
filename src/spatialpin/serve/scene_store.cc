#include "spatialpin/serve/scene_store.h"

#include <random>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin::serve {
namespace {

std::string RandomId() {
  thread_local std::random_device device;
  std::string id;
  for (int i = 0; i < 4; ++i) id += fmt::format("{:08x}", device());
  return id;
}

}  // namespace

SceneStore::SceneStore(size_t capacity) : capacity_(capacity) {
  if (capacity < 1) throw Error("scene store: the capacity must be at least 1 scene");
}

std::string SceneStore::Add(std::shared_ptr<const ServedScene> scene) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string id;
  do id = RandomId();
  while (by_id_.count(id));
  entries_.emplace_front(id, std::move(scene));
  by_id_[id] = entries_.begin();
  while (entries_.size() > capacity_) {
    by_id_.erase(entries_.back().first);
    entries_.pop_back();
  }
  return id;
}

std::shared_ptr<const ServedScene> SceneStore::Find(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) return nullptr;
  entries_.splice(entries_.begin(), entries_, it->second);
  return it->second->second;
}

size_t SceneStore::Size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace spatialpin::serve

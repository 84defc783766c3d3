#include "spatialpin/scene/scene.h"

namespace spatialpin {

const SceneObject* Scene::Find(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

}  // namespace spatialpin

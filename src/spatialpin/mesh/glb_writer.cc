#include "spatialpin/mesh/glb_writer.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include <fmt/format.h>
#include <tiny_gltf.h>  // Debian's tinygltf is a compiled library: no implementation macros here

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Appends raw little-endian data to buffer 0 and returns an accessor over it.
int AddAccessor(tinygltf::Model& model, const void* data, size_t bytes, size_t count, int component_type, int type,
                int target) {
  auto& buffer = model.buffers[0].data;
  const size_t offset = buffer.size();  // every element here is 4-byte aligned
  buffer.resize(offset + bytes);
  std::memcpy(buffer.data() + offset, data, bytes);

  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;
  model.bufferViews.push_back(view);

  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  accessor.componentType = component_type;
  accessor.count = count;
  accessor.type = type;
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

tinygltf::Mesh ToGltf(tinygltf::Model& model, const GlbScene::Mesh& in) {
  const TriangleMesh& m = in.mesh;
  std::vector<float> positions;
  positions.reserve(3 * m.vertices.size());
  for (const auto& v : m.vertices) positions.insert(positions.end(), {v.x(), v.y(), v.z()});
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = 0;
  const int pos = AddAccessor(model, positions.data(), positions.size() * sizeof(float), m.vertices.size(),
                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
  // glTF requires POSITION bounds.
  const auto [lo, hi] = m.Bounds();
  model.accessors[pos].minValues = {lo.x(), lo.y(), lo.z()};
  model.accessors[pos].maxValues = {hi.x(), hi.y(), hi.z()};
  primitive.attributes["POSITION"] = pos;

  if (m.HasColors()) {
    // RGBA rather than RGB: some readers expand VEC3 colours into RGBA and leave alpha undefined.
    std::vector<float> colors;
    colors.reserve(4 * m.vertices.size());
    for (const auto& c : m.vertex_colors) colors.insert(colors.end(), {c.x(), c.y(), c.z(), 1.f});
    primitive.attributes["COLOR_0"] =
        AddAccessor(model, colors.data(), colors.size() * sizeof(float), m.vertices.size(),
                    TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  std::vector<uint32_t> indices;
  indices.reserve(3 * m.faces.size());
  for (const auto& f : m.faces)
    indices.insert(indices.end(), {static_cast<uint32_t>(f[0]), static_cast<uint32_t>(f[1]), static_cast<uint32_t>(f[2])});
  primitive.indices = AddAccessor(model, indices.data(), indices.size() * sizeof(uint32_t), indices.size(),
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Mesh mesh;
  mesh.name = in.name;
  mesh.primitives.push_back(primitive);
  return mesh;
}

tinygltf::Node ToGltf(const GlbScene::Node& in) {
  tinygltf::Node node;
  node.name = in.name;
  node.mesh = in.mesh;
  const Sim3& t = in.parent_from_node;
  if (!t.translation.isZero()) node.translation = {t.translation.x(), t.translation.y(), t.translation.z()};
  if (!t.rotation.coeffs().isApprox(Eigen::Quaterniond::Identity().coeffs()))
    node.rotation = {t.rotation.x(), t.rotation.y(), t.rotation.z(), t.rotation.w()};  // glTF order: x y z w
  if (t.scale != 1.0) node.scale = {t.scale, t.scale, t.scale};
  return node;
}

void AddAnimation(tinygltf::Model& model, const GlbScene::Animation& in, size_t node_count, const std::string& file) {
  const size_t n = in.times_s.size();
  if (n == 0 || in.translations.size() != n || in.rotations.size() != n)
    throw Error(fmt::format("{}: animation \"{}\" needs the same number (> 0) of times, translations and rotations "
                            "(got {}, {}, {})",
                            file, in.name, n, in.translations.size(), in.rotations.size()));
  if (in.node < 0 || in.node >= static_cast<int>(node_count))
    throw Error(fmt::format("{}: animation \"{}\" names node {} but the scene has {} nodes", file, in.name, in.node,
                            node_count));
  std::vector<float> times, translations, rotations;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(in.times_s[i]) || in.times_s[i] < 0 || (i > 0 && in.times_s[i] <= in.times_s[i - 1]))
      throw Error(fmt::format("{}: animation \"{}\": key times must be finite, non-negative and increasing (key {})",
                              file, in.name, i));
    times.push_back(static_cast<float>(in.times_s[i]));
    const Eigen::Vector3d& t = in.translations[i];
    translations.insert(translations.end(), {static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z())});
    const Eigen::Quaterniond q = in.rotations[i].normalized();
    rotations.insert(rotations.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()),
                                       static_cast<float>(q.w())});  // glTF order: x y z w
  }
  const int input = AddAccessor(model, times.data(), times.size() * sizeof(float), n, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                TINYGLTF_TYPE_SCALAR, 0);
  model.accessors[input].minValues = {times.front()};  // glTF requires the input's bounds
  model.accessors[input].maxValues = {times.back()};
  tinygltf::Animation animation;
  animation.name = in.name;
  const auto add_channel = [&](const std::vector<float>& values, int type, const char* path) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = AddAccessor(model, values.data(), values.size() * sizeof(float), n, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 type, 0);
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = in.node;
    channel.target_path = path;
    animation.channels.push_back(channel);
  };
  add_channel(translations, TINYGLTF_TYPE_VEC3, "translation");
  add_channel(rotations, TINYGLTF_TYPE_VEC4, "rotation");
  model.animations.push_back(animation);
}

}  // namespace

int GlbScene::Add(const std::string& name, const TriangleMesh& mesh, const Sim3& parent_from_node) {
  meshes.push_back({name, mesh});
  nodes.push_back({name, static_cast<int>(meshes.size()) - 1, parent_from_node});
  return static_cast<int>(nodes.size()) - 1;
}

void WriteGlb(const std::filesystem::path& path, const GlbScene& scene) {
  const std::string file = path.string();
  if (scene.nodes.empty()) throw Error(fmt::format("{}: glTF scene to write has no nodes", file));
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "spatialpin";
  model.buffers.emplace_back();

  // glTF's default material is fully metallic, which renders vertex colours
  // almost black without an environment map; use a plain diffuse one.
  tinygltf::Material material;
  material.name = "vertex_color";
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 1.0;
  model.materials.push_back(material);

  for (const auto& m : scene.meshes) {
    ValidateMeshForWriting(m.mesh, fmt::format("{} (mesh \"{}\")", file, m.name));
    model.meshes.push_back(ToGltf(model, m));
  }
  tinygltf::Scene gltf_scene;
  for (size_t i = 0; i < scene.nodes.size(); ++i) {
    const auto& n = scene.nodes[i];
    if (n.mesh < 0 || n.mesh >= static_cast<int>(scene.meshes.size()))
      throw Error(fmt::format("{}: node \"{}\" names mesh {} but the scene has {} meshes", file, n.name, n.mesh,
                              scene.meshes.size()));
    model.nodes.push_back(ToGltf(n));
    gltf_scene.nodes.push_back(static_cast<int>(i));
  }
  model.scenes.push_back(gltf_scene);
  model.defaultScene = 0;
  for (const auto& a : scene.animations) AddAnimation(model, a, scene.nodes.size(), file);

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/false, /*writeBinary=*/true))
    throw Error(fmt::format("{}: tinygltf could not serialise the scene", file));
  WriteFileAtomic(path, stream.str());
}

Sim3 GltfFromWorld() {
  return Sim3(1.0, Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())), Eigen::Vector3d::Zero());
}

}  // namespace spatialpin

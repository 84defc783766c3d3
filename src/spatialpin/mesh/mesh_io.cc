#include "spatialpin/mesh/mesh_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/mesh/ply_reader.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

TriangleMesh FromAssimp(const aiMesh& m) {
  TriangleMesh out;
  out.vertices.reserve(m.mNumVertices);
  for (unsigned i = 0; i < m.mNumVertices; ++i)
    out.vertices.emplace_back(m.mVertices[i].x, m.mVertices[i].y, m.mVertices[i].z);
  if (m.HasVertexColors(0)) {
    out.vertex_colors.reserve(m.mNumVertices);
    for (unsigned i = 0; i < m.mNumVertices; ++i)
      out.vertex_colors.emplace_back(m.mColors[0][i].r, m.mColors[0][i].g, m.mColors[0][i].b);
  }
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines left after triangulation
    out.faces.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
  }
  return out;
}

TriangleMesh ReadWithAssimp(const std::string& file) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0)
    throw Error(fmt::format("{}: cannot read mesh (corrupt, truncated or unsupported?): {}", file, importer.GetErrorString()));
  TriangleMesh mesh;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    TriangleMesh part = FromAssimp(*scene->mMeshes[i]);
    if (!part.faces.empty()) mesh.Append(part);
  }
  return mesh;
}

// The checks and the unit rule shared by every format.
TriangleMesh CheckedInMetres(TriangleMesh mesh, const std::string& file, MeshUnits units) {
  if (mesh.faces.empty()) throw Error(fmt::format("{}: mesh holds no triangles", file));
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) throw Error(fmt::format("{}: mesh has non-finite vertex coordinates", file));
  // A mesh of no extent or no area makes every later step divide by zero ("focal lengths fx=-nan").
  const auto [lo, hi] = mesh.Bounds();
  const Eigen::Vector3d span = hi - lo;
  bool has_area = false;
  for (size_t f = 0; f < mesh.faces.size() && !has_area; ++f) {
    const auto& t = mesh.faces[f];
    if (t.minCoeff() < 0 || t.maxCoeff() >= static_cast<int>(mesh.vertices.size())) continue;
    has_area = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm() > 0;
  }
  if (!has_area || !(span.maxCoeff() > 0))
    throw Error(fmt::format("{}: mesh is degenerate: its {} triangles have no area (extent {} x {} x {})", file,
                            mesh.faces.size(), span.x(), span.y(), span.z()));
  bool millimetres = units == MeshUnits::kMillimetres;
  if (units == MeshUnits::kAuto) {
    const auto [lo, hi] = mesh.Bounds();
    millimetres = (hi - lo).norm() > kAutoMillimetreDiagonal;
  }
  if (millimetres)
    for (auto& v : mesh.vertices) v *= 0.001f;
  return mesh;
}

uint8_t ColorByte(float c) { return static_cast<uint8_t>(std::lround(std::clamp(c, 0.f, 1.f) * 255.f)); }

// Little-endian regardless of the host, as the PLY header promises.
template <typename T>
void AppendLe(std::string& out, T value) {
  const auto bits = std::bit_cast<std::conditional_t<sizeof(T) == 4, uint32_t, uint8_t>>(value);
  for (size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
}

}  // namespace

TriangleMesh ReadMesh(const std::filesystem::path& path, MeshUnits units) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: mesh file does not exist", file));
  // A 200 MB OBJ took over 120 s to read; object models are far smaller.
  constexpr std::uintmax_t kMaxMeshFileBytes = 128u << 20;
  if (const auto bytes = std::filesystem::file_size(path); bytes > kMaxMeshFileBytes)
    throw Error(fmt::format("{}: mesh file is {} MB; at most {} MB is read", file, bytes >> 20, kMaxMeshFileBytes >> 20));
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  return CheckedInMetres(extension == ".ply" ? ReadPly(path) : ReadWithAssimp(file), file, units);
}

void ValidateMeshForWriting(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.empty())
    throw Error(fmt::format("{}: mesh to write is empty ({} vertices, {} faces)", what, mesh.vertices.size(),
                            mesh.faces.size()));
  if (!mesh.vertex_colors.empty() && mesh.vertex_colors.size() != mesh.vertices.size())
    throw Error(fmt::format("{}: mesh has {} colours for {} vertices", what, mesh.vertex_colors.size(),
                            mesh.vertices.size()));
  const int n = static_cast<int>(mesh.vertices.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    if (mesh.faces[f].minCoeff() < 0 || mesh.faces[f].maxCoeff() >= n)
      throw Error(fmt::format("{}: face {} indexes a vertex outside 0..{}", what, f, n - 1));
}

void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh, PlyFormat format) {
  ValidateMeshForWriting(mesh, path.string());
  const bool binary = format == PlyFormat::kBinaryLittleEndian;
  const bool colors = mesh.HasColors();
  std::string out = fmt::format(
      "ply\nformat {} 1.0\ncomment written by spatialpin, metres\nelement vertex {}\n"
      "property float x\nproperty float y\nproperty float z\n{}"
      "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
      binary ? "binary_little_endian" : "ascii", mesh.vertices.size(),
      colors ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "", mesh.faces.size());

  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    if (binary) {
      for (int k = 0; k < 3; ++k) AppendLe(out, v[k]);
      if (colors)
        for (int k = 0; k < 3; ++k) AppendLe(out, ColorByte(mesh.vertex_colors[i][k]));
    } else {
      out += fmt::format("{} {} {}", v.x(), v.y(), v.z());  // shortest exact float text
      if (colors) {
        const Eigen::Vector3f& c = mesh.vertex_colors[i];
        out += fmt::format(" {} {} {}", ColorByte(c.x()), ColorByte(c.y()), ColorByte(c.z()));
      }
      out += '\n';
    }
  }
  for (const auto& f : mesh.faces) {
    if (binary) {
      AppendLe(out, uint8_t{3});
      for (int k = 0; k < 3; ++k) AppendLe(out, static_cast<int32_t>(f[k]));
    } else {
      out += fmt::format("3 {} {} {}\n", f[0], f[1], f[2]);
    }
  }
  WriteFileAtomic(path, out);
}

}  // namespace spatialpin

#pragma once

#include <filesystem>
#include <string>

#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// The unit the coordinates of a mesh file are in. The library works in metres;
// YCB and BOP meshes are in millimetres.
enum class MeshUnits {
  kMetres,
  kMillimetres,
  // Millimetres when the bounding-box diagonal exceeds kAutoMillimetreDiagonal
  // (an object more than 10 m across is implausible on a table, one less than
  // 10 mm across is implausible as a mesh in millimetres), metres otherwise.
  kAuto,
};
inline constexpr double kAutoMillimetreDiagonal = 10.0;

// Reads PLY (any extension case) with our own reader (ply_reader.h), and OBJ,
// glTF or GLB with assimp: polygons are triangulated, identical vertices
// joined (assimp only; PLY vertices are kept as in the file), node transforms
// applied, all meshes of the file merged into one, and vertex colours kept
// when every part has them. Returns the mesh in metres. Throws
// spatialpin::Error naming the file when it is missing, unreadable or
// corrupt, holds no triangles, or has non-finite coordinates.
TriangleMesh ReadMesh(const std::filesystem::path& path, MeshUnits units);

enum class PlyFormat { kBinaryLittleEndian, kAscii };

// Writes a PLY (float x y z, uchar red green blue when the mesh has colours,
// int vertex_indices), atomically. Throws spatialpin::Error naming the file for
// an empty mesh or face indices out of range.
void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh,
              PlyFormat format = PlyFormat::kBinaryLittleEndian);

// Throws spatialpin::Error naming `what` when the mesh is empty, has a face
// index out of range, or colours that do not match the vertices.
void ValidateMeshForWriting(const TriangleMesh& mesh, const std::string& what);

}  // namespace spatialpin

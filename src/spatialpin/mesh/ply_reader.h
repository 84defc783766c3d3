#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "spatialpin/mesh/triangle_mesh.h"

namespace spatialpin {

// Our own PLY reader (assimp 5.2's binary PLY parser takes body bytes that
// look like whitespace for part of the header and crashes on some of our own
// files). Reads `format ascii|binary_little_endian|binary_big_endian 1.0`
// with any elements in any order:
//  - element vertex: x y z of any scalar type; red green blue as integers
//    (0-255) or floats (0-1), kept only when all three are present; every
//    other property (alpha, normals, texture coordinates, ...) skipped;
//  - element face: a list property vertex_indices (or vertex_index), polygons
//    fan-triangulated, faces with fewer than three corners dropped;
//  - any other element (scalar or list properties) skipped.
// The body starts right after the '\n' (or "\r\n") ending the end_header line.
// Returns the mesh in the file's units, vertices in file order, possibly with
// no faces (a point cloud). Throws spatialpin::Error naming the file for a bad
// header (not PLY, unknown format or type, no vertex element, missing x/y/z,
// no end_header), a body that ends early or holds unparsable or out-of-range
// values, or a face index outside the vertices.
TriangleMesh ReadPly(const std::filesystem::path& path);

// The same on the bytes of a file; `what` names it in error messages.
TriangleMesh ParsePly(std::string_view bytes, const std::string& what);

}  // namespace spatialpin

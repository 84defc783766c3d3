#include "spatialpin/mesh/ply_reader.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;

// Appends `value` with the given byte order, independently of the reader.
template <typename T>
void Put(std::string& out, T value, bool big_endian) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  const bool swap = big_endian != (std::endian::native == std::endian::big);
  for (size_t i = 0; i < sizeof(T); ++i) out.push_back(raw[swap ? sizeof(T) - 1 - i : i]);
}

std::string ErrorOf(const std::string& bytes) {
  try {
    ParsePly(bytes, "test.ply");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

constexpr const char* kUnitSquareHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
constexpr const char* kUnitSquareVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

TEST(PlyReader, BigEndianWithMixedTypesAndColours) {
  // x as double, y as int16, z as float32 alias, colours as uchar; a uint32 index list.
  std::string ply =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment big endian\r\nobj_info made by the test\r\n"
      "element vertex 3\r\nproperty double x\r\nproperty int16 y\r\nproperty float32 z\r\n"
      "property uchar red\r\nproperty uchar green\r\nproperty uchar blue\r\n"
      "element face 1\r\nproperty list uint8 uint32 vertex_indices\r\nend_header\r\n";
  const double xs[3] = {0.125, -2.5, 1e-3};
  const int16_t ys[3] = {-7, 300, 0};
  const float zs[3] = {0.1f, -0.2f, 3.f};
  for (int i = 0; i < 3; ++i) {
    Put(ply, xs[i], true);
    Put(ply, ys[i], true);
    Put(ply, zs[i], true);
    for (const uint8_t c : {uint8_t(255 * (i == 0)), uint8_t(51), uint8_t(0)}) Put(ply, c, true);
  }
  Put(ply, uint8_t{3}, true);
  for (const uint32_t idx : {2u, 0u, 1u}) Put(ply, idx, true);

  const TriangleMesh m = ParsePly(ply, "be.ply");
  ASSERT_EQ(m.vertices.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(m.vertices[i].x(), static_cast<float>(xs[i]));
    EXPECT_EQ(m.vertices[i].y(), static_cast<float>(ys[i]));
    EXPECT_EQ(m.vertices[i].z(), zs[i]);
  }
  ASSERT_TRUE(m.HasColors());
  EXPECT_EQ(m.vertex_colors[0], Eigen::Vector3f(1.f, 0.2f, 0.f));
  EXPECT_EQ(m.vertex_colors[1], Eigen::Vector3f(0.f, 0.2f, 0.f));
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.faces[0], Eigen::Vector3i(2, 0, 1));
}

TEST(PlyReader, ExtraVertexPropertiesAreSkippedAndFloatColoursKept) {
  // Normals, a double and a list among the vertex properties, float colours 0-1.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float nx\nproperty float x\nproperty float ny\nproperty float y\nproperty float nz\n"
      "property double quality\nproperty float z\nproperty list uchar float texcoord\n"
      "property float red\nproperty float green\nproperty float blue\nproperty float alpha\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 3; ++i) {
    Put(ply, 9.f, false);           // nx
    Put(ply, 1.f * i, false);       // x
    Put(ply, 9.f, false);           // ny
    Put(ply, 2.f * i, false);       // y
    Put(ply, 9.f, false);           // nz
    Put(ply, 1e300, false);         // quality: infinite as a float, must not leak into the mesh
    Put(ply, 0.5f + i, false);      // z
    Put(ply, uint8_t(i), false);    // texcoord list of i floats
    for (int k = 0; k < i; ++k) Put(ply, 7.f, false);
    for (const float c : {0.25f, 2.f, -1.f, 0.5f}) Put(ply, c, false);  // colours clamped to [0, 1]
  }
  Put(ply, uint8_t{3}, false);
  for (const int32_t idx : {0, 1, 2}) Put(ply, idx, false);

  const TriangleMesh m = ParsePly(ply, "extra.ply");
  ASSERT_EQ(m.vertices.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(m.vertices[i], Eigen::Vector3f(1.f * i, 2.f * i, 0.5f + i));
  ASSERT_TRUE(m.HasColors());
  for (const auto& c : m.vertex_colors) EXPECT_EQ(c, Eigen::Vector3f(0.25f, 1.f, 0.f));
  ASSERT_EQ(m.faces.size(), 1u);
}

TEST(PlyReader, QuadsAndPentagonAreFanTriangulated) {
  const std::string ply = std::string(
                              "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                              "end_header\n") +
                          "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n-0.5 0.5 0\n"
                          "4 0 1 2 3\n5 0 1 2 4 5\n2 0 1\n3 3 2 1\n";
  const TriangleMesh m = ParsePly(ply, "poly.ply");
  // Quad: 2 triangles, pentagon: 3, the two-corner face none, the triangle 1.
  const std::vector<Eigen::Vector3i> expected = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 4}, {0, 4, 5}, {3, 2, 1}};
  EXPECT_EQ(m.faces, expected);
  EXPECT_FALSE(m.HasColors());
}

TEST(PlyReader, OtherElementBetweenVertexAndFaceIsSkipped) {
  // A binary element with a list property (variable size) between vertices and
  // faces, and the 'vertex_index' spelling with a ushort count and uint index.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement material 2\nproperty int id\nproperty list uchar short names\n"
      "property double weight\nelement face 2\nproperty uchar flags\nproperty list ushort uint vertex_index\n"
      "end_header\n";
  for (const float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) Put(ply, v, false);
  for (int id = 0; id < 2; ++id) {
    Put(ply, int32_t(id), false);
    Put(ply, uint8_t(3 + id), false);
    for (int k = 0; k < 3 + id; ++k) Put(ply, int16_t(-1), false);
    Put(ply, 0.5, false);
  }
  for (const auto& tri : {std::array<uint32_t, 3>{0, 1, 2}, std::array<uint32_t, 3>{0, 2, 3}}) {
    Put(ply, uint8_t{0xff}, false);
    Put(ply, uint16_t{3}, false);
    for (const uint32_t idx : tri) Put(ply, idx, false);
  }
  const TriangleMesh m = ParsePly(ply, "material.ply");
  const std::vector<Eigen::Vector3i> expected = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(m.faces, expected);
  EXPECT_EQ(m.vertices[2], Eigen::Vector3f(1.f, 1.f, 0.f));
}

TEST(PlyReader, BodyStartsRightAfterTheEndHeaderLine) {
  // The first body byte is '\n' (float 0.04 = 0a d7 23 3d): the byte assimp 5.2
  // took for whitespace. Bytes must be read as data, not skipped.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (const float v : {0.04f, 0.f, 0.f, 0.f, 0.04f, 0.f, 0.f, 0.f, 0.04f}) Put(ply, v, false);
  Put(ply, uint8_t{3}, false);
  for (const int32_t idx : {0, 1, 2}) Put(ply, idx, false);
  ASSERT_EQ(ply[ply.find("end_header\n") + 11], '\n');
  const TriangleMesh m = ParsePly(ply, "nl.ply");
  EXPECT_EQ(m.vertices[0], Eigen::Vector3f(0.04f, 0.f, 0.f));
  EXPECT_EQ(m.vertices[2], Eigen::Vector3f(0.f, 0.f, 0.04f));
}

TEST(PlyReader, PointCloudHasNoFaces) {
  const TriangleMesh m = ParsePly(std::string(kUnitSquareHeader) + "end_header\n" + kUnitSquareVertices, "pc.ply");
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_TRUE(m.faces.empty());
}

TEST(PlyReader, BadFilesAreErrorsNamingTheFileAndProblem) {
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string good = kUnitSquareHeader + faces + kUnitSquareVertices + "3 0 1 2\n";
  ASSERT_EQ(ParsePly(good, "good.ply").faces.size(), 1u);

  struct Case {
    std::string bytes, problem;
  };
  std::string binary_truncated =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  for (int k = 0; k < 5; ++k) Put(binary_truncated, 1.f, false);  // 5 of 6 floats
  const Case cases[] = {
      {"", "not a PLY file"},
      {"solid ascii stl\n", "not a PLY file"},
      {std::string(kUnitSquareHeader) + faces.substr(0, faces.size() - 11), "no end_header"},
      {std::string(kUnitSquareHeader) + faces + kUnitSquareVertices, "ends early"},
      {std::string(kUnitSquareHeader) + faces + "0 0 0\n1 0 0\n", "element 'vertex' record 2 of 4"},
      {binary_truncated, "ends early (truncated file?) in element 'vertex' record 1 of 2"},
      {std::string(kUnitSquareHeader) + faces + kUnitSquareVertices + "3 0 1 4\n", "vertex index 4 outside 0..3"},
      {std::string(kUnitSquareHeader) + faces + kUnitSquareVertices + "3 0 -1 2\n", "vertex index -1"},
      {std::string(kUnitSquareHeader) + faces + kUnitSquareVertices + "3 0 1.5 2\n", "not a valid int"},
      {std::string(kUnitSquareHeader) + faces + kUnitSquareVertices + "300 0 1 2\n", "'300' is not a valid uchar"},
      {std::string(kUnitSquareHeader) + faces + "0 0 zero\n", "'zero' is not a valid float"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n", "unknown type 'half'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
       "no property z"},
      {"ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format"},
      {"ply\nformat ascii 2.0\nend_header\n", "format <encoding> 1.0"},
      {"ply\nelement vertex 0\nproperty float x\nend_header\n", "no format line"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "element <name> <count>"},
      {"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n",
       "no vertex element"},
      {std::string(kUnitSquareHeader) + "element face 1\nproperty list uchar int corners\nend_header\n",
       "no list property vertex_indices"},
      {std::string(kUnitSquareHeader) + "element face 1\nproperty list float int vertex_indices\nend_header\n",
       "count type is not an integer"},
      {std::string(kUnitSquareHeader) + "element vertex 1\nproperty float x\nend_header\n",
       "more than one 'vertex' element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nwhatever\nend_header\n", "unknown keyword"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(c.bytes);
    EXPECT_THAT(message, HasSubstr("test.ply")) << c.problem;
    EXPECT_THAT(message, HasSubstr(c.problem));
  }
}

TEST(PlyReader, SignedBinaryListCountBelowZeroIsAnError) {
  std::string ply = std::string(kUnitSquareHeader);
  ply.replace(ply.find("ascii"), 5, "binary_little_endian");
  ply += "element face 1\nproperty list char int vertex_indices\nend_header\n";
  for (int k = 0; k < 12; ++k) Put(ply, 0.f, false);
  Put(ply, int8_t{-2}, false);
  EXPECT_THAT(ErrorOf(ply), HasSubstr("negative length -2"));
}

TEST(PlyReader, HugeDeclaredCountsFailAsTruncatedWithoutAllocating) {
  std::string ply = std::string(kUnitSquareHeader);
  ply.replace(ply.find("vertex 4"), 8, "vertex 2000000000");
  EXPECT_THAT(ErrorOf(ply + "end_header\n0 0 0\n"), HasSubstr("ends early"));
  ply.replace(ply.find("vertex 2000000000"), 17, "vertex 3000000000");
  EXPECT_THAT(ErrorOf(ply + "end_header\n"), HasSubstr("more than a mesh can index"));
}

// An element of no property declared 10^13 times: its records hold nothing,
// so the mesh is read at once (the reader once counted them one by one).
TEST(PlyReader, AnElementOfNoPropertyIsSkippedWhateverItsCount) {
  const std::string ply = std::string(kUnitSquareHeader) +
                          "element nothing 14444444444444\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n" + kUnitSquareVertices + "4 0 1 2 3\n";
  const TriangleMesh m = ParsePly(ply, "empty_records.ply");
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.faces.size(), 2u);
}

}  // namespace
}  // namespace spatialpin

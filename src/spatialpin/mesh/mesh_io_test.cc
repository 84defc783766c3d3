#include "spatialpin/mesh/mesh_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"

#include "spatialpin/util/temp_dir_test.h"

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class MeshIoTest : public testing::TempDirTest {
 protected:
  fs::path WriteText(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
};

// A coloured tetrahedron with non-round coordinates, faces CCW seen from outside.
TriangleMesh ColouredTetrahedron() {
  TriangleMesh m;
  m.vertices = {{0.f, 0.f, 0.f}, {0.1234567f, 0.f, 0.f}, {0.f, 0.2f, 0.f}, {0.f, 0.f, 0.3333333f}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.vertex_colors = {{1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {0.f, 0.f, 1.f}, {0.5f, 0.25f, 0.75f}};
  return m;
}

// Same faces in the same order with the same corner positions and colours,
// whatever the reader did to the vertex order.
void ExpectSameTriangles(const TriangleMesh& expected, const TriangleMesh& actual, float pos_tol, float color_tol) {
  ASSERT_EQ(actual.vertices.size(), expected.vertices.size());
  ASSERT_EQ(actual.faces.size(), expected.faces.size());
  ASSERT_EQ(actual.HasColors(), expected.HasColors());
  for (size_t f = 0; f < expected.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int e = expected.faces[f][k], a = actual.faces[f][k];
      EXPECT_LE((expected.vertices[e] - actual.vertices[a]).cwiseAbs().maxCoeff(), pos_tol) << "face " << f;
      if (expected.HasColors())
        EXPECT_LE((expected.vertex_colors[e] - actual.vertex_colors[a]).cwiseAbs().maxCoeff(), color_tol)
            << "face " << f;
    }
}

using testing::ExpectErrorNaming;

TEST_F(MeshIoTest, BinaryPlyRoundTripKeepsPositionsAndColours) {
  const TriangleMesh m = ColouredTetrahedron();
  WritePly(dir_ / "t.ply", m);
  std::ifstream in(dir_ / "t.ply", std::ios::binary);
  std::string first_lines;
  std::getline(in, first_lines);
  std::getline(in, first_lines);
  EXPECT_EQ(first_lines, "format binary_little_endian 1.0");
  // Positions are stored as float32: exact. Colours as bytes: within half a step.
  ExpectSameTriangles(m, ReadMesh(dir_ / "t.ply", MeshUnits::kMetres), 0.f, 0.5f / 255.f + 1e-6f);
}

TEST_F(MeshIoTest, AsciiPlyRoundTripWithAndWithoutColours) {
  TriangleMesh m = ColouredTetrahedron();
  WritePly(dir_ / "c.ply", m, PlyFormat::kAscii);
  ExpectSameTriangles(m, ReadMesh(dir_ / "c.ply", MeshUnits::kMetres), 0.f, 0.5f / 255.f + 1e-6f);
  m.vertex_colors.clear();
  WritePly(dir_ / "p.ply", m, PlyFormat::kAscii);
  const TriangleMesh back = ReadMesh(dir_ / "p.ply", MeshUnits::kMetres);
  EXPECT_FALSE(back.HasColors());
  ExpectSameTriangles(m, back, 0.f, 0.f);
}

TEST_F(MeshIoTest, ObjQuadIsTriangulated) {
  const fs::path p = WriteText("quad.obj",
                               "# unit square in z = 0.5\n"
                               "v 0 0 0.5\nv 1 0 0.5\nv 1 1 0.5\nv 0 1 0.5\n"
                               "f 1 2 3 4\n");
  const TriangleMesh m = ReadMesh(p, MeshUnits::kMetres);
  EXPECT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.faces.size(), 2u);
  // Two triangles covering the unit square: total area 1, both facing +z.
  double area = 0;
  for (const auto& f : m.faces) {
    const Eigen::Vector3f n = (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]);
    EXPECT_GT(n.z(), 0.f);
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 1.0, 1e-6);
  for (const auto& v : m.vertices) EXPECT_FLOAT_EQ(v.z(), 0.5f);
}

TEST_F(MeshIoTest, MillimetresAreScaledToMetres) {
  TriangleMesh mm = ColouredTetrahedron();
  for (auto& v : mm.vertices) v *= 1000.f;  // diagonal ~ 400 mm
  WritePly(dir_ / "mm.ply", mm);
  const TriangleMesh explicit_mm = ReadMesh(dir_ / "mm.ply", MeshUnits::kMillimetres);
  const TriangleMesh guessed = ReadMesh(dir_ / "mm.ply", MeshUnits::kAuto);
  const TriangleMesh as_metres = ReadMesh(dir_ / "mm.ply", MeshUnits::kMetres);
  const TriangleMesh expected = ColouredTetrahedron();
  ExpectSameTriangles(expected, explicit_mm, 1e-6f, 1.f);
  ExpectSameTriangles(expected, guessed, 1e-6f, 1.f);
  EXPECT_NEAR(as_metres.vertices[1].x(), 123.4567f, 1e-3f);

  // A mesh already in metres is left alone by kAuto.
  WritePly(dir_ / "m.ply", expected);
  ExpectSameTriangles(expected, ReadMesh(dir_ / "m.ply", MeshUnits::kAuto), 0.f, 1.f);
}

TEST_F(MeshIoTest, AutoUnitsRuleIsTheDiagonalThreshold) {
  // Diagonals just below and just above 10 (units of the file).
  for (const float edge : {5.7f, 5.8f}) {  // diagonal = edge * sqrt(3): 9.87 and 10.05
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {edge, 0, 0}, {0, edge, 0}, {edge, edge, edge}};
    m.faces = {{0, 1, 2}, {1, 3, 2}};
    WritePly(dir_ / "e.ply", m);
    const float expected_x = edge * std::sqrt(3.f) > kAutoMillimetreDiagonal ? edge * 0.001f : edge;
    EXPECT_NEAR(ReadMesh(dir_ / "e.ply", MeshUnits::kAuto).Bounds().second.x(), expected_x, 1e-6) << edge;
  }
}

TEST_F(MeshIoTest, BadFilesAreErrorsNamingThePath) {
  ExpectErrorNaming([&] { ReadMesh(dir_ / "missing.ply", MeshUnits::kMetres); }, dir_ / "missing.ply",
                    "does not exist");
  const fs::path empty = WriteText("empty.ply", "");
  ExpectErrorNaming([&] { ReadMesh(empty, MeshUnits::kMetres); }, empty, "not a PLY file");
  const fs::path corrupt = WriteText("corrupt.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000\n"
                                                    "property float x\nend_header\n\x01\x02");
  ExpectErrorNaming([&] { ReadMesh(corrupt, MeshUnits::kMetres); }, corrupt, "");
  const fs::path junk = WriteText("junk.obj", "this is not an obj file at all\n");
  ExpectErrorNaming([&] { ReadMesh(junk, MeshUnits::kMetres); }, junk, "");
  const fs::path points = WriteText("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ExpectErrorNaming([&] { ReadMesh(points, MeshUnits::kMetres); }, points, "");
}

// The primitives whose binary PLY crashed assimp 5.2 (body bytes that look like
// whitespace right after end_header) and one that did not, with colours.
TEST_F(MeshIoTest, PrimitivesRoundTripExactlyInBothPlyFormats) {
  for (TriangleMesh m : {MakeCylinder(0.04, 0.16).mesh, MakeBox(0.14, 0.08, 0.1).mesh, MakeBox(1, 1, 1).mesh,
                         MakeSphere(0.05).mesh}) {
    m.vertex_colors.clear();
    for (size_t i = 0; i < m.vertices.size(); ++i)  // every byte value 0..255 is representable exactly
      m.vertex_colors.emplace_back((i % 256) / 255.f, ((7 * i) % 256) / 255.f, 1.f);
    for (const PlyFormat format : {PlyFormat::kBinaryLittleEndian, PlyFormat::kAscii}) {
      WritePly(dir_ / "p.ply", m, format);
      const TriangleMesh back = ReadMesh(dir_ / "p.ply", MeshUnits::kAuto);
      // Vertices are kept in file order, so everything compares index by index.
      EXPECT_EQ(back.vertices, m.vertices);
      EXPECT_EQ(back.faces, m.faces);
      ASSERT_EQ(back.vertex_colors.size(), m.vertex_colors.size());
      for (size_t i = 0; i < m.vertex_colors.size(); ++i)
        EXPECT_LE((back.vertex_colors[i] - m.vertex_colors[i]).cwiseAbs().maxCoeff(), 1e-6f) << i;
    }
  }
}

TEST_F(MeshIoTest, PlyExtensionIsCaseInsensitive) {
  const TriangleMesh m = ColouredTetrahedron();
  WritePly(dir_ / "UPPER.PLY", m);
  ExpectSameTriangles(m, ReadMesh(dir_ / "UPPER.PLY", MeshUnits::kMetres), 0.f, 0.5f / 255.f + 1e-6f);
}

TEST_F(MeshIoTest, PlyPointCloudAndNonFiniteCoordinatesAreErrors) {
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\n";
  const fs::path cloud = WriteText("cloud.ply", header + "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  ExpectErrorNaming([&] { ReadMesh(cloud, MeshUnits::kMetres); }, cloud, "holds no triangles");
  const fs::path nan = WriteText("nan.ply", header + "element face 1\nproperty list uchar int vertex_indices\n"
                                                     "end_header\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  ExpectErrorNaming([&] { ReadMesh(nan, MeshUnits::kMetres); }, nan, "non-finite");
  const fs::path big = WriteText("big.ply", header + "element face 1\nproperty list uchar int vertex_indices\n"
                                                     "end_header\n0 0 0\n1 1e300 0\n0 1 0\n3 0 1 2\n");
  ExpectErrorNaming([&] { ReadMesh(big, MeshUnits::kMetres); }, big, "non-finite");
}

TEST_F(MeshIoTest, DegenerateAndHugeMeshFilesAreRefused) {
  const fs::path point = WriteText("point.obj", "v 0.5 0.5 0.5\nv 0.5 0.5 0.5\nv 0.5 0.5 0.5\nf 1 2 3\n");
  ExpectErrorNaming([&] { ReadMesh(point, MeshUnits::kMetres); }, point, "mesh is degenerate");
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const fs::path line = WriteText("line.ply", header + "0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");  // collinear: no area
  ExpectErrorNaming([&] { ReadMesh(line, MeshUnits::kMetres); }, line, "its 1 triangles have no area");
  // Sparse: 129 MB on disk in no time, past the cap before any byte is parsed.
  const fs::path huge = dir_ / "huge.obj";
  std::ofstream(huge).close();
  fs::resize_file(huge, 129u << 20);
  ExpectErrorNaming([&] { ReadMesh(huge, MeshUnits::kMetres); }, huge, "mesh file is 129 MB; at most 128 MB");
}

TEST_F(MeshIoTest, WritingAnEmptyOrBrokenMeshIsAnError) {
  ExpectErrorNaming([&] { WritePly(dir_ / "e.ply", TriangleMesh()); }, dir_ / "e.ply", "empty");
  TriangleMesh m = ColouredTetrahedron();
  m.faces.push_back({0, 1, 4});
  ExpectErrorNaming([&] { WritePly(dir_ / "b.ply", m); }, dir_ / "b.ply", "face 4");
  m = ColouredTetrahedron();
  m.vertex_colors.pop_back();
  ExpectErrorNaming([&] { WritePly(dir_ / "c.ply", m); }, dir_ / "c.ply", "3 colours for 4 vertices");
  EXPECT_FALSE(fs::exists(dir_ / "e.ply"));
}

}  // namespace
}  // namespace spatialpin

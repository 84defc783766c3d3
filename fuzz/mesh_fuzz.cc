// Meshes: PLY with our reader, OBJ through assimp.
#include "fuzz/fuzz_support.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/mesh/ply_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace spatialpin;
  const std::string bytes = fuzz::Text(data, size);
  fuzz::Refusing([&] { ParsePly(bytes, "fuzz.ply"); });
  fuzz::Refusing([&] { ReadMesh(fuzz::WriteScratch("mesh.obj", bytes), MeshUnits::kAuto); });
  return 0;
}

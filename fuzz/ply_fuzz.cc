// PLY through our own reader alone: mesh_fuzz also reads every input as an
// OBJ through assimp, whose importer set-up per input holds it to about ten
// inputs a second; here the PLY parser gets hundreds.
#include "fuzz/fuzz_support.h"
#include "spatialpin/mesh/ply_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  spatialpin::fuzz::Refusing([&] { spatialpin::ParsePly(spatialpin::fuzz::Text(data, size), "fuzz.ply"); });
  return 0;
}

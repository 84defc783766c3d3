// Model cards (the JSON beside an ONNX model).
#include "fuzz/fuzz_support.h"
#include "spatialpin/models/model_card.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace spatialpin;
  const auto path = fuzz::WriteScratch("model.json", fuzz::Text(data, size));
  fuzz::Refusing([&] { ModelCard::Load(path); });
  return 0;
}

// Questions, through the parser and the geometric answerer.
#include "fuzz/fuzz_support.h"
#include "spatialpin/reason/answer_test_scene.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/reason/question_parse.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace spatialpin;
  static const Scene scene = testing::AnswerTestScene();
  const std::string q = fuzz::Text(data, size);
  fuzz::Refusing([&] { FindObjectMentions(q, scene); });
  fuzz::Refusing([&] { AnswerGeometric(scene, q); });
  return 0;
}

// A frame folder's camera.json and objects.json, and a scene.json.
#include <opencv2/core.hpp>

#include "fuzz/fuzz_support.h"
#include "spatialpin/image/camera_json.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace spatialpin;
  namespace fs = std::filesystem;
  static const fs::path frame = [] {
    const fs::path dir = fuzz::ScratchDir() / "frame";
    fs::create_directories(dir);
    WriteRgb(dir / "rgb.png", cv::Mat(12, 16, CV_8UC3, cv::Scalar(10, 20, 30)));
    return dir;
  }();
  const std::string text = fuzz::Text(data, size);
  fuzz::Refusing([&] { ReadCameraJson(fuzz::WriteScratch("camera.json", text)); });
  fuzz::WriteScratch("frame/objects.json", text);
  fuzz::Refusing([&] { LoadFrame(frame); });
  fuzz::Refusing([&] { ReadSceneJson(fuzz::WriteScratch("scene.json", text)); });
  return 0;
}

#include "spatialpin/models/backend_spec.h"

#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

TEST(BackendSpec, ParsesEachKind) {
  EXPECT_EQ(ParseBackendSpec("sensor", "--depth").kind, "sensor");
  const BackendSpec onnx = ParseBackendSpec("onnx:/m/a:b.onnx", "--depth");
  EXPECT_EQ(onnx.kind, "onnx");
  EXPECT_EQ(onnx.path, "/m/a:b.onnx");
  const BackendSpec k = ParseBackendSpec("kserve:http://127.0.0.1:8000/#depth_v2", "--depth");
  EXPECT_EQ(k.url, "http://127.0.0.1:8000");
  EXPECT_EQ(k.model, "depth_v2");
  EXPECT_DOUBLE_EQ(ParseBackendSpec("fov:55.5", "--intrinsics").value, 55.5);
  EXPECT_DOUBLE_EQ(ParseBackendSpec("exif:23.5", "--intrinsics").value, 23.5);
}

TEST(BackendSpec, RejectsIncompleteSpecsNamingTheOption) {
  for (const char* bad : {"onnx:", "kserve:http://h:1", "kserve:ftp://h#m", "fov:200", "fov:x", "exif:-1", "", "x:y", "lidar", "sensor:x"}) {
    try {
      ParseBackendSpec(bad, "--depth");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--depth"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace spatialpin

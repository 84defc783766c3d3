// A robot camera's RGB-D frame with no boxes: `scene` finds the objects on the
// support plane, and with a VLM (a real OpenAI-compatible server on loopback)
// names them from the numbered marks.

#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/temp_dir_test.h"
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib

namespace spatialpin {
namespace {
namespace fs = std::filesystem;
using spatialpin::testing::CompletionBody;
using spatialpin::testing::FakeOpenAiServer;
using spatialpin::testing::Quote;
using spatialpin::testing::RunCli;
using spatialpin::testing::ScriptedReply;
using spatialpin::testing::TwoObjectSceneReplies;
using ::testing::HasSubstr;

class ProposalsFlow : public spatialpin::testing::TempDirTest {
 protected:
  // A synth frame with only its image, depth and camera.
  fs::path BareFrame() {
    EXPECT_EQ(RunCli("synth --scenes 1 --seed 4 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code, 0);
    const fs::path frame = dir_ / "synth" / "scene_0000";
    for (const char* gone : {"objects.json", "masks", "masks_amodal", "meshes"}) fs::remove_all(frame / gone);
    return frame;
  }
  nlohmann::json Objects(const fs::path& out) {
    std::ifstream in(out / "scene.json");
    return nlohmann::json::parse(in).at("objects");
  }
};

TEST_F(ProposalsFlow, WithoutAVlmTheObjectsAreNumbered) {
  const fs::path frame = BareFrame();
  const auto r = RunCli("scene " + Quote(frame) + " -o " + Quote(dir_ / "out"), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json objects = Objects(dir_ / "out");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0]["name"], "object 0");
  EXPECT_EQ(objects[1]["name"], "object 1");
  EXPECT_EQ(objects[0]["status"], "ok");
}

TEST_F(ProposalsFlow, WithAVlmEachNumberedRegionIsNamed) {
  const fs::path frame = BareFrame();
  std::vector<ScriptedReply> script = {{200, CompletionBody("Region 0: first thing\nRegion 1: second thing")}};
  for (const ScriptedReply& s : TwoObjectSceneReplies()) script.push_back(s);
  FakeOpenAiServer server(script);
  const auto r = RunCli("scene " + Quote(frame) + " -o " + Quote(dir_ / "out") + " --vlm-base-url " + server.BaseUrl() +
                            " --vlm --vlm-model test-model",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json objects = Objects(dir_ / "out");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0]["name"], "first thing");
  EXPECT_EQ(objects[1]["name"], "second thing");
  const auto received = server.received();
  ASSERT_GE(received.size(), 2u);
  EXPECT_THAT(received[0].body["messages"].back()["content"][0]["text"].get<std::string>(),
              HasSubstr("Region <number>: <name>"));
}

// A real robot camera's frame (YCB-V 629: image, depth, camera; no boxes, no
// names): the five objects on the table are found, shown to the VLM as
// numbered marks, named from its reply, and reconstructed.
TEST_F(ProposalsFlow, ARealRgbdFrameWithoutBoxesGivesNamedObjects) {
  const fs::path src = fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real" / "ycbv-scene50-im629";
  if (!fs::exists(src)) GTEST_SKIP() << src << " is absent (../shared is not part of a user's clone)";
  const fs::path frame = dir_ / "robot";
  fs::create_directories(frame);
  fs::copy_file(src / "rgb" / "000629.png", frame / "rgb.png");
  fs::copy_file(src / "depth" / "000629.png", frame / "depth.png");
  std::ofstream(frame / "camera.json") << R"({"K": [[1066.778, 0, 312.9869], [0, 1067.487, 241.3109], [0, 0, 1]],)"
                                       << R"( "width": 640, "height": 480, "depth_scale_m": 0.0001})";
  const std::vector<std::string> names = {"cereal box", "power drill", "banana", "cracker box", "mustard bottle"};
  std::string regions, objects;
  for (std::size_t i = 0; i < names.size(); ++i) {
    regions += fmt::format("Region {}: {}\n", i, names[i]);
    objects += fmt::format("Object {}: name={}; color=red; texture=matte; location=middle\n", i, names[i]);
  }
  FakeOpenAiServer server({{200, CompletionBody(regions)},
                           {200, CompletionBody(objects)},
                           {200, CompletionBody("Visual cues: a table seen from above at an angle.\nConclusion: horizontal")},
                           {200, CompletionBody("Five objects on a chessboard.")}});
  const auto r = RunCli("scene " + Quote(frame) + " -o " + Quote(dir_ / "out") + " --vlm-base-url " + server.BaseUrl() +
                            " --vlm --vlm-model test-model",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json found = Objects(dir_ / "out");
  ASSERT_EQ(found.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(found[i]["name"], names[i]);
    EXPECT_EQ(found[i]["status"], "ok") << found[i].dump();
  }
  // The marks the VLM was shown and each region's mask are in the output.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "segmentation" / "marks.png"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "segmentation" / "proposals" / "obj_4.png"));
  // The cracker box (ground truth: 16.4 cm tall, standing on the table) is
  // found whole, not as a face.
  const double cracker_height_m = found[3]["size_m"][2].get<double>();
  EXPECT_NEAR(cracker_height_m, 0.164, 0.04);
}

}  // namespace
}  // namespace spatialpin

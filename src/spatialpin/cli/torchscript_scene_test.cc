// An RGB-only photo (rgb.png and names: no depth, no camera, no boxes) through
// `scene`, `ask` and `run` with every model in-process: the README's
// examples/torchscript/models.json, five TorchScript test models of the real
// architectures (random weights, so the figures are meaningless; the path is
// the one a user's real exports take).

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {
namespace fs = std::filesystem;
using spatialpin::testing::Quote;
using spatialpin::testing::RunCli;
using ::testing::HasSubstr;

class TorchScriptScene : public spatialpin::testing::TempDirTest {
 protected:
  // A synth photo stripped to what a phone gives: its pixels, and the names
  // of the objects to find.
  fs::path RgbOnlyFrame() {
    EXPECT_EQ(RunCli("synth --scenes 1 --seed 3 --min-objects 2 --max-objects 2 -o " + Quote(dir_ / "synth"), dir_).code,
              0);
    const fs::path synth = dir_ / "synth" / "scene_0000";
    const fs::path frame = dir_ / "photo";
    fs::create_directories(frame);
    fs::copy_file(synth / "rgb.png", frame / "rgb.png");
    std::ofstream(frame / "objects.json") << R"([{"id": 0, "name": "mug"}, {"id": 1, "name": "box"}])";
    return frame;
  }
  static std::string Config() { return Quote(fs::path(SPATIALPIN_SOURCE_DIR) / "examples/torchscript/models.json"); }
  static nlohmann::json Json(const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  }
};

TEST_F(TorchScriptScene, AnRgbOnlyPhotoBecomesAScene) {
  const fs::path frame = RgbOnlyFrame();
  const auto r = RunCli("scene " + Quote(frame) + " -o " + Quote(dir_ / "out") + " --config " + Config(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json scene = Json(dir_ / "out" / "scene.json");
  // The camera came from the FOV model (the frame has none).
  EXPECT_GT(scene.at("camera").at("K")[0][0].get<double>(), 0.0);
  EXPECT_EQ(scene.at("camera").at("width"), 640);
  // The detector turned both names into boxes, the segmenter into masks, the
  // depth model into points: random weights give meaningless sizes, but
  // every object got through every model.
  ASSERT_EQ(scene.at("objects").size(), 2u);
  for (const nlohmann::json& o : scene["objects"]) EXPECT_EQ(o.at("status"), "ok") << o.dump();
  // The two-step segmentation inpainted with LaMa.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "segmentation" / "background.png"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "scene.glb"));
}

TEST_F(TorchScriptScene, AskAndRunGoEndToEnd) {
  const fs::path frame = RgbOnlyFrame();
  const auto ask = RunCli("ask " + Quote(frame) + " -q 'How far is the mug from the box?' --config " + Config(), dir_);
  ASSERT_EQ(ask.code, 0) << ask.err;
  EXPECT_THAT(ask.out, HasSubstr("apart"));
  const auto run = RunCli("run " + Quote(frame) + " -o " + Quote(dir_ / "run") + " -q 'How tall is the mug?' --config " +
                              Config(),
                          dir_);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir_ / "run" / "report.html"));
}

}  // namespace
}  // namespace spatialpin

// Runs the built `spatialpin` binary the way a user does: exit codes, help,
// error lines, and synth -> scene -> eval scene -> render end to end.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/models/backends/kserve_fake_test.h"  // last: httplib

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct RunResult {
  int code = -1;
  std::string out, err;
};

// One scratch folder for the whole binary; the synth output and the
// reconstructions are made once and shared by the end-to-end tests.
class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("spatialpin_cli_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
    root_ = nullptr;
  }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(SPATIALPIN_CLI)) << SPATIALPIN_CLI << " is missing: build the spatialpin_cli target";
  }

  static const fs::path& Root() { return *root_; }

  // Runs `spatialpin <args>` with stdout and stderr captured in files.
  static RunResult Run(const std::string& args) {
    static int counter = 0;
    const fs::path out = Root() / ("run_" + std::to_string(counter) + ".out");
    const fs::path err = Root() / ("run_" + std::to_string(counter++) + ".err");
    const std::string cmd = std::string("'") + SPATIALPIN_CLI + "' " + args + " >'" + out.string() + "' 2>'" +
                            err.string() + "'";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    return r;
  }

  static std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

  // synth (2 scenes) and scene on each, once.
  static void EnsureReconstructed() {
    if (reconstructed_) return;
    const RunResult synth = Run("synth --scenes 2 --seed 5 --width 320 --height 240 -o " + Q(Root() / "synth"));
    ASSERT_EQ(synth.code, 0) << synth.err;
    for (const char* s : {"scene_0000", "scene_0001"}) {
      const RunResult scene = Run("scene " + Q(Root() / "synth" / s) + " -o " + Q(Root() / "pred" / s));
      ASSERT_EQ(scene.code, 0) << scene.err;
    }
    reconstructed_ = true;
  }

  static fs::path* root_;
  static bool reconstructed_;
};

fs::path* Cli::root_ = nullptr;
bool Cli::reconstructed_ = false;

TEST_F(Cli, VersionPrintsTheVersion) {
  const RunResult r = Run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr(std::string("spatialpin ") + SPATIALPIN_VERSION));
}

TEST_F(Cli, HelpExitsZeroEverywhere) {
  for (const char* cmd : {"", "synth", "render", "scene", "bench", "eval", "eval scene"}) {
    const RunResult r = Run(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("Usage")) << cmd;
  }
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(Run("frobnicate").code, 2);
  EXPECT_EQ(Run("synth --frobnicate -o " + Q(Root() / "never")).code, 2);
  EXPECT_EQ(Run("").code, 2);                                             // a subcommand is required
  EXPECT_EQ(Run("render " + Q(Root()) + " -o " + Q(Root() / "x.png")).code, 2);  // neither --scene nor --gt
  EXPECT_EQ(Run("render " + Q(Root()) + " --scene a --gt b -o x.png").code, 2);  // both
  EXPECT_EQ(Run("render " + Q(Root()) + " --gt b -o x.png --layer normals").code, 2);
  EXPECT_FALSE(fs::exists(Root() / "never"));
}

TEST_F(Cli, MissingFrameFolderIsOneErrorLineNamingIt) {
  const fs::path missing = Root() / "no_such_frame";
  for (const std::string& args : {"scene " + Q(missing) + " -o " + Q(Root() / "out_missing"),
                                  "render " + Q(missing) + " --gt " + Q(missing / "gt.json") + " -o " +
                                      Q(Root() / "missing.png")}) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.code, 1) << args;
    const auto lines = Lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_THAT(lines[0], StartsWith("spatialpin: error:"));
    EXPECT_THAT(lines[0], HasSubstr(missing.string()));
  }
  EXPECT_FALSE(fs::exists(Root() / "out_missing"));
}

TEST_F(Cli, EndToEndSynthSceneEvalRender) {
  EnsureReconstructed();
  for (const char* s : {"scene_0000", "scene_0001"}) {
    for (const char* f : {"rgb.png", "depth.png", "camera.json", "objects.json", "gt.json", "questions.jsonl"})
      EXPECT_TRUE(fs::exists(Root() / "synth" / s / f)) << s << "/" << f;
    for (const char* f : {"scene.json", "context.txt", "axes.png", "scene.glb"})
      EXPECT_TRUE(fs::exists(Root() / "pred" / s / f)) << s << "/" << f;
    const auto scene = nlohmann::json::parse(ReadFile(Root() / "pred" / s / "scene.json"));
    EXPECT_EQ(scene["schema"], "spatialpin-scene/1");
    EXPECT_FALSE(scene["objects"].empty());
  }

  const RunResult eval =
      Run("eval scene --json --gt-dir " + Q(Root() / "synth") + " --pred-dir " + Q(Root() / "pred"));
  ASSERT_EQ(eval.code, 0) << eval.err;
  const auto report = nlohmann::json::parse(eval.out);
  EXPECT_EQ(report["counts"]["missing"], 0);
  EXPECT_GT(report["counts"]["ok"].get<int>(), 0);
  EXPECT_LT(report["summary"]["center_err_m"]["median"].get<double>(), 0.01);

  // A mis-oriented box costs IoU quickly (24 degrees off gives 0.89), so the
  // pooled median carries the 0.9 bar and each object a looser one.
  std::vector<double> ious;
  for (const char* s : {"scene_0000", "scene_0001"}) {
    const fs::path frame = Root() / "synth" / s;
    const fs::path png = Root() / (std::string(s) + "_overlay.png");
    const RunResult r =
        Run("render " + Q(frame) + " --scene " + Q(Root() / "pred" / s / "scene.json") + " -o " + Q(png) + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto doc = nlohmann::json::parse(r.out);
    ASSERT_FALSE(doc["objects"].empty());
    for (const auto& o : doc["objects"]) {
      if (o["status"] != "ok") continue;
      EXPECT_EQ(o["mask"], "amodal") << s << " object " << o["id"];  // synth frames have amodal masks
      EXPECT_GT(o["iou"].get<double>(), 0.8) << s << " object " << o["id"];
      ious.push_back(o["iou"].get<double>());
    }
    const cv::Mat overlay = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(overlay.type(), CV_8UC3);
    EXPECT_EQ(overlay.cols, 320);
    EXPECT_EQ(overlay.rows, 240);
  }
  ASSERT_FALSE(ious.empty());
  std::sort(ious.begin(), ious.end());
  EXPECT_GT(ious[ious.size() / 2], 0.9);
}

// The ground truth's own meshes and poses reproduce the synth masks and depth
// that the generator rendered independently of the CLI.
TEST_F(Cli, RenderOfTheGroundTruthMatchesTheFrame) {
  EnsureReconstructed();
  const fs::path frame = Root() / "synth" / "scene_0000";
  const RunResult r = Run("render " + Q(frame) + " --gt " + Q(frame / "gt.json") + " --layer depth --json -o " +
                          Q(Root() / "gt_depth.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& o : nlohmann::json::parse(r.out)["objects"]) EXPECT_GT(o["iou"].get<double>(), 0.98) << o;

  const cv::Mat rendered = cv::imread((Root() / "gt_depth.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat written = cv::imread((frame / "depth.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(rendered.type(), CV_16U);
  ASSERT_EQ(written.size(), rendered.size());
  int covered = 0, agree = 0;
  for (int v = 0; v < rendered.rows; ++v)
    for (int u = 0; u < rendered.cols; ++u) {
      const int d = rendered.at<uint16_t>(v, u);
      if (d == 0) continue;
      ++covered;
      agree += std::abs(d - static_cast<int>(written.at<uint16_t>(v, u))) <= 1;
    }
  EXPECT_GT(covered, 500);
  EXPECT_GT(agree, 0.98 * covered);  // objects in front of the table: the same surfaces, to the millimetre
}

// The mask layer is the union of the objects' silhouettes; the ids layer
// gives each object its own colour.
TEST_F(Cli, RenderMaskAndIdLayers) {
  EnsureReconstructed();
  const fs::path frame = Root() / "synth" / "scene_0000";
  const std::string base = "render " + Q(frame) + " --gt " + Q(frame / "gt.json");
  ASSERT_EQ(Run(base + " --layer mask -o " + Q(Root() / "gt_mask.png")).code, 0);
  ASSERT_EQ(Run(base + " --layer ids -o " + Q(Root() / "gt_ids.png")).code, 0);
  const auto gt = nlohmann::json::parse(ReadFile(frame / "gt.json"));

  const cv::Mat mask = cv::imread((Root() / "gt_mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_8U);
  cv::Mat expected = cv::Mat::zeros(mask.size(), CV_8U);
  for (const auto& o : gt["objects"]) {
    const std::string name = "obj_" + std::to_string(o["id"].get<int>()) + ".png";
    expected |= cv::imread((frame / "masks_amodal" / name).string(), cv::IMREAD_GRAYSCALE);
  }
  const double iou = static_cast<double>(cv::countNonZero(mask & expected)) / cv::countNonZero(mask | expected);
  EXPECT_GT(iou, 0.99);

  const cv::Mat ids = cv::imread((Root() / "gt_ids.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ids.type(), CV_8UC3);
  std::map<int, int> colours;  // packed BGR -> pixels
  for (int v = 0; v < ids.rows; ++v)
    for (int u = 0; u < ids.cols; ++u) {
      const cv::Vec3b c = ids.at<cv::Vec3b>(v, u);
      const int packed = c[0] << 16 | c[1] << 8 | c[2];
      if (packed != 0) ++colours[packed];
    }
  EXPECT_EQ(colours.size(), gt["objects"].size());
  int covered = 0;
  for (const auto& [colour, pixels] : colours) covered += pixels;
  EXPECT_EQ(covered, cv::countNonZero(mask));
}

TEST_F(Cli, RenderNamesAMissingSceneJson) {
  EnsureReconstructed();
  const fs::path missing = Root() / "pred" / "nowhere.json";
  const RunResult r = Run("render " + Q(Root() / "synth" / "scene_0000") + " --scene " + Q(missing) + " -o " +
                          Q(Root() / "x.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr(missing.string()));
  EXPECT_FALSE(fs::exists(Root() / "x.png"));
}

TEST_F(Cli, RenderWritesNeitherIntoTheFrameNorANonPng) {
  EnsureReconstructed();
  const fs::path frame = Root() / "synth" / "scene_0000";
  const std::string base = "render " + Q(frame) + " --gt " + Q(frame / "gt.json") + " -o ";
  const RunResult into_frame = Run(base + Q(frame / "overlay.png"));
  EXPECT_EQ(into_frame.code, 1);
  EXPECT_THAT(into_frame.err, HasSubstr("input frame folder"));
  EXPECT_FALSE(fs::exists(frame / "overlay.png"));
  const RunResult jpeg = Run(base + Q(Root() / "overlay.jpg"));
  EXPECT_EQ(jpeg.code, 1);
  EXPECT_THAT(jpeg.err, HasSubstr(".png"));
  EXPECT_FALSE(fs::exists(Root() / "overlay.jpg"));
}

TEST_F(Cli, SceneRefusesForeignAndInputFolders) {
  EnsureReconstructed();
  const fs::path frame = Root() / "synth" / "scene_0000";
  const fs::path foreign = Root() / "foreign";
  fs::create_directories(foreign);
  std::ofstream(foreign / "notes.txt") << "mine";
  const RunResult into_foreign = Run("scene " + Q(frame) + " -o " + Q(foreign));
  EXPECT_EQ(into_foreign.code, 1);
  EXPECT_THAT(into_foreign.err, HasSubstr(foreign.string()));
  EXPECT_EQ(ReadFile(foreign / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(foreign / "scene.json"));

  const std::string rgb_before = ReadFile(frame / "rgb.png");
  const RunResult into_input = Run("scene " + Q(frame) + " -o " + Q(frame));
  EXPECT_EQ(into_input.code, 1);
  EXPECT_THAT(into_input.err, HasSubstr("input"));
  EXPECT_FALSE(fs::exists(frame / "scene.json"));
  EXPECT_EQ(ReadFile(frame / "rgb.png"), rgb_before);
}

std::map<std::string, std::string> FolderBytes(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = ReadFile(e.path());
  return files;
}

TEST_F(Cli, SynthIsDeterministic) {
  const std::string args = "synth --scenes 2 --seed 5 --width 320 --height 240 -o ";
  ASSERT_EQ(Run(args + Q(Root() / "det_a")).code, 0);
  ASSERT_EQ(Run(args + Q(Root() / "det_b") + " --threads 1").code, 0);
  const auto a = FolderBytes(Root() / "det_a"), b = FolderBytes(Root() / "det_b");
  EXPECT_GT(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs";
  }
}

}  // namespace

namespace {

// Masks from box prompts: the frame keeps its boxes (objects.json) but loses
// its masks; `scene --segmenter box-depth` segments, runs the two-step
// occlusion-free segmentation, writes each step, and reconstructs.
TEST_F(Cli, SceneSegmentsFromBoxPromptsWithTheTwoStepSegmentation) {
  const fs::path synth = Root() / "boxes_synth";
  const RunResult s = Run("synth --scenes 1 --seed 11 --width 320 --height 240 --min-objects 3 -o " + Q(synth));
  ASSERT_EQ(s.code, 0) << s.err;
  const fs::path frame = synth / "scene_0000";
  fs::remove_all(frame / "masks");
  fs::remove_all(frame / "masks_amodal");
  const fs::path out = Root() / "boxes_pred";
  const RunResult r = Run("scene " + Q(frame) + " -o " + Q(out) + " --segmenter box-depth");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"background.png", "background_depth.png", "background_mask.png"})
    EXPECT_TRUE(fs::exists(out / "segmentation" / f)) << f;
  for (const char* d : {"occluded", "inpaint_masks", "inpainted", "occlusion_free"})
    EXPECT_TRUE(fs::exists(out / "segmentation" / d / "obj_0.png")) << d;

  const RunResult eval = Run("eval scene --json --gt " + Q(frame / "gt.json") + " --pred " + Q(out / "scene.json"));
  ASSERT_EQ(eval.code, 0) << eval.err;
  const auto report = nlohmann::json::parse(eval.out);
  EXPECT_EQ(report["counts"]["failed"], 0);
  EXPECT_LT(report["summary"]["center_err_m"]["median"].get<double>(), 0.02);

  const RunResult bad = Run("scene " + Q(frame) + " -o " + Q(Root() / "boxes_bad") + " --segmenter sam");
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("--segmenter \"sam\""));
  EXPECT_FALSE(fs::exists(Root() / "boxes_bad"));  // a bad backend name creates nothing
}

}  // namespace

// Perception models from the command line: the tiny generated ONNX box
// segmenter and inpainter (models/testdata), and text prompts through a
// KServe v2 detector on loopback, alone and from a --config file.
namespace {

const fs::path kModels = fs::path(SPATIALPIN_SOURCE_DIR) / "src/spatialpin/models/testdata";

// Drops a synth frame's masks: the boxes and descriptions stay in objects.json.
fs::path PromptOnly(const fs::path& frame) {
  fs::remove_all(frame / "masks");
  fs::remove_all(frame / "masks_amodal");
  return frame;
}

const char* kSynthOne = "synth --scenes 1 --seed 11 --width 320 --height 240 --min-objects 3 -o ";

nlohmann::json Objects(const fs::path& frame) { return nlohmann::json::parse(ReadFile(frame / "objects.json")); }

TEST_F(Cli, SceneRunsOnnxBoxSegmenterAndInpainter) {
  ASSERT_EQ(Run(kSynthOne + Q(Root() / "onnx_synth")).code, 0);
  const fs::path frame = PromptOnly(Root() / "onnx_synth" / "scene_0000");
  const fs::path out = Root() / "onnx_pred";
  const RunResult r = Run("scene " + Q(frame) + " -o " + Q(out) + " --segmenter onnx:" + Q(kModels / "box_mask.json") +
                          " --inpainter onnx:" + Q(kModels / "fill_inpaint.onnx"));
  ASSERT_EQ(r.code, 0) << r.err;
  // The box model's mask is its box; the fill model paints the removed objects rgb (51, 102, 153).
  const auto objects = Objects(frame);
  const auto box_of = [](const nlohmann::json& o) {
    const auto b = o["box"];
    return cv::Rect(b[0].get<int>(), b[1].get<int>(), b[2].get<int>(), b[3].get<int>());
  };
  const int id0 = objects[0]["id"];
  const cv::Mat mask = cv::imread((out / "segmentation/occluded" / ("obj_" + std::to_string(id0) + ".png")).string(),
                                  cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(mask.empty());
  const cv::Rect box0 = box_of(objects[0]), box1 = box_of(objects[1]);
  const cv::Point inner0 = (box0.tl() + box0.br()) / 2, inner1 = (box1.tl() + box1.br()) / 2;
  EXPECT_EQ(mask.at<uchar>(inner0), 255);
  EXPECT_EQ(mask.at<uchar>(box0.y + box0.height + 8 < 240 ? box0.y + box0.height + 8 : 0, box0.x), 0);
  const cv::Mat inpainted =
      cv::imread((out / "segmentation/inpainted" / ("obj_" + std::to_string(id0) + ".png")).string());
  if (!box0.contains(inner1)) {  // object 1's centre is removed (and painted) in object 0's step 2
    const cv::Vec3b fill = inpainted.at<cv::Vec3b>(inner1);
    EXPECT_NEAR(fill[0], 153, 2);
    EXPECT_NEAR(fill[1], 102, 2);
    EXPECT_NEAR(fill[2], 51, 2);
  }
  EXPECT_TRUE(fs::exists(out / "scene.json"));

  const RunResult missing = Run("scene " + Q(frame) + " -o " + Q(Root() / "onnx_bad") + " --segmenter onnx:" +
                                Q(Root() / "absent.onnx"));
  EXPECT_EQ(missing.code, 1);
  EXPECT_THAT(missing.err, HasSubstr("absent.onnx"));
  EXPECT_FALSE(fs::exists(Root() / "onnx_bad"));
}

// A detector on loopback that knows the frame's objects: each description's
// box (from objects.json) in its 80x60 input's pixels, with a weak decoy.
std::map<std::string, spatialpin::testing::FakeModel> Detector(const nlohmann::json& objects) {
  std::map<std::string, std::vector<float>> boxes;
  for (const auto& o : objects) {
    const auto b = o["box"];
    const float x = b[0].get<float>() / 4, y = b[1].get<float>() / 4, w = b[2].get<float>() / 4, h = b[3].get<float>() / 4;
    boxes[o["description"].get<std::string>()] = {x, y, x + w, y + h};
  }
  spatialpin::testing::FakeModel owl{
      spatialpin::testing::ImageModelMetadata("owl", 60, 80, "boxes"),
      [boxes](const nlohmann::json& req, httplib::Response&) -> nlohmann::json {
        const auto text = spatialpin::testing::InputNamed(req, "text")["data"][0].get<std::string>();
        std::vector<float> out = {0, 0, 4, 4}, scores = {0.2f};
        if (boxes.count(text)) {
          out.insert(out.end(), boxes.at(text).begin(), boxes.at(text).end());
          scores.push_back(0.8f);
        }
        return {{{"name", "boxes"}, {"datatype", "FP32"}, {"shape", {scores.size(), 4}}, {"data", out}},
                {{"name", "scores"}, {"datatype", "FP32"}, {"shape", {scores.size()}}, {"data", scores}}};
      }};
  return {{"owl", owl}};
}

TEST_F(Cli, SceneSegmentsFromTextPromptsThroughAKServeDetector) {
  ASSERT_EQ(Run(kSynthOne + Q(Root() / "text_synth")).code, 0);
  const fs::path frame = PromptOnly(Root() / "text_synth" / "scene_0000");
  spatialpin::testing::FakeKServe server(Detector(Objects(frame)));
  const fs::path out = Root() / "text_pred";
  const RunResult r = Run("scene " + Q(frame) + " -o " + Q(out) + " --segmenter box-depth --detector kserve:" +
                          server.Url() + "#owl");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GE(server.infer_calls(), 2 * int(Objects(frame).size()));  // both steps detect
  for (const char* d : {"occluded", "inpainted", "occlusion_free"})
    EXPECT_TRUE(fs::exists(out / "segmentation" / d / "obj_0.png")) << d;
  const RunResult eval = Run("eval scene --json --gt " + Q(frame / "gt.json") + " --pred " + Q(out / "scene.json"));
  ASSERT_EQ(eval.code, 0) << eval.err;
  const auto report = nlohmann::json::parse(eval.out);
  EXPECT_EQ(report["counts"]["failed"], 0);
  EXPECT_LT(report["summary"]["center_err_m"]["median"].get<double>(), 0.02);

  // The same from a config file; a flag overrides its entry.
  const fs::path config = Root() / "models.json";
  std::ofstream(config) << nlohmann::json({{"segmenter", "box-depth"},
                                           {"detector", "kserve:" + server.Url() + "#owl"},
                                           {"inpainter", "lama-typo"}})
                               .dump();
  const RunResult typo = Run("scene " + Q(frame) + " -o " + Q(Root() / "cfg_bad") + " --config " + Q(config));
  EXPECT_EQ(typo.code, 1);
  EXPECT_THAT(typo.err, HasSubstr("\"inpainter\""));
  // A config file is checked whole when read, so the flag overrides a valid entry.
  std::ofstream(config) << nlohmann::json({{"segmenter", "box-depth"},
                                           {"detector", "kserve:" + server.Url() + "#owl"},
                                           {"inpainter", "telea"}})
                               .dump();
  const RunResult cfg =
      Run("scene " + Q(frame) + " -o " + Q(Root() / "cfg_pred") + " --config " + Q(config) + " --inpainter ns");
  ASSERT_EQ(cfg.code, 0) << cfg.err;
  EXPECT_TRUE(fs::exists(Root() / "cfg_pred" / "segmentation" / "background.png"));

  const RunResult no_segmenter = Run("scene " + Q(frame) + " -o " + Q(Root() / "det_only") + " --detector kserve:" +
                                     server.Url() + "#owl");
  EXPECT_EQ(no_segmenter.code, 1);
  EXPECT_THAT(no_segmenter.err, HasSubstr("--detector needs a box-prompted --segmenter"));
}

}  // namespace

// The written dataset: byte-for-byte determinism, answers recomputed here
// from gt.json alone, realism knobs, and the overwrite rules.
#include "spatialpin/synth/synth_dataset.h"

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "spatialpin/image/image_io.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/error.h"

namespace spatialpin::synth {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("spatialpin_synth_test_" + name);
  fs::remove_all(dir);
  return dir;
}

SynthOptions SmallOptions() {
  SynthOptions o;
  o.width = 200;
  o.height = 150;
  o.min_objects = 2;
  return o;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::map<std::string, std::string> AllFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = ReadBytes(e.path());
  return files;
}

nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(ReadBytes(p)); }

std::vector<nlohmann::json> ReadQuestions(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::istringstream lines(ReadBytes(p));
  for (std::string line; std::getline(lines, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

Eigen::Vector3d Vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

TEST(SynthDataset, SameSeedSameBytesOtherSeedOtherBytes) {
  const fs::path a = TempDir("det_a"), b = TempDir("det_b"), c = TempDir("det_c");
  WriteSynthDataset(a, 3, 42, SmallOptions(), false, 1);
  WriteSynthDataset(b, 3, 42, SmallOptions(), false, 2);  // threads do not matter
  WriteSynthDataset(c, 3, 43, SmallOptions(), false, 1);
  const auto fa = AllFiles(a), fb = AllFiles(b), fc = AllFiles(c);
  ASSERT_GT(fa.size(), 3u * 8);
  EXPECT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(fb.at(name) == bytes) << name << " differs between two runs with the same seed";
  }
  EXPECT_NE(fa.at("scene_0000/rgb.png"), fc.at("scene_0000/rgb.png"));
  EXPECT_NE(fa.at("scene_0000/gt.json"), fc.at("scene_0000/gt.json"));
  // The frame folders load with the shared loader.
  const Frame frame = LoadFrame(a / "scene_0000");
  EXPECT_EQ(frame.masks.size(), frame.amodal_masks.size());
  EXPECT_EQ(frame.objects.size(), ReadJson(a / "scene_0000" / "gt.json")["objects"].size());
}

// Recomputes every answer from gt.json's own fields, as an answerer would
// have to get them right.
TEST(SynthDataset, AnswersAgreeWithGroundTruth) {
  const fs::path dir = TempDir("answers");
  const auto index = WriteSynthDataset(dir, 6, 7, SmallOptions(), false, 1);
  std::map<std::string, int> families;
  int yes = 0, no = 0;
  for (const auto& entry : index["scenes"]) {
    const fs::path scene = dir / entry["name"].get<std::string>();
    const auto gt = ReadJson(scene / "gt.json");
    EXPECT_EQ(gt["schema"], "spatialpin-synth-gt/1");
    const auto& objs = gt["objects"];
    const auto tilt = [&](int id) { return objs[id]["tilt_from_vertical_deg"].get<double>(); };
    const auto center = [&](int id) { return Vec(objs[id]["center_world"]); };
    const auto size = [&](int id) { return Vec(objs[id]["size_m"]); };
    const auto questions = ReadQuestions(scene / "questions.jsonl");
    EXPECT_EQ(questions.size(), entry["questions"].get<size_t>());
    int scene_yes = 0, scene_no = 0;
    for (const auto& q : questions) {
      const std::string family = q["template"];
      ++families[family];
      const auto ids = q["objects"].get<std::vector<int>>();
      const int a = ids[0], b = ids.size() > 1 ? ids[1] : -1;
      const auto& answer = q["answer"];
      const std::string text = q["question"];
      EXPECT_NE(text.find(objs[a]["name"].get<std::string>()), std::string::npos) << text;
      EXPECT_EQ(q["frames"][0], entry["name"]);
      if (answer["type"] == "number") {
        const double v = answer["value"];
        double expected = NAN;
        if (family == "distance") expected = (center(a) - center(b)).norm();
        if (family == "width_of") expected = size(a).x();
        if (family == "depth_of") expected = size(a).y();
        if (family == "height_of") expected = size(a).z();
        if (family == "tilt_angle") expected = tilt(a);
        if (family == "angle_between")
          expected = std::acos(std::clamp(Vec(objs[a]["axes"]["z"]).dot(Vec(objs[b]["axes"]["z"])), -1.0, 1.0)) * 180 /
                     std::numbers::pi;
        EXPECT_NEAR(v, expected, 1e-6) << text;
        continue;
      }
      // Qualitative: the relation "A <family> B" by the documented definitions.
      std::map<std::string, double> key_a, key_b;
      const auto keys = [&](int id) {
        return std::map<std::string, double>{{"left_of", -center(id).x()},
                                             {"behind", center(id).y()},
                                             {"above", center(id).z()},
                                             {"bigger", objs[id]["volume_m3"].get<double>()},
                                             {"taller", objs[id]["top_height_m"].get<double>()},
                                             {"wider", size(id).x()},
                                             {"more_tilted", tilt(id)}};
      };
      if (answer["type"] == "object") {
        EXPECT_EQ(answer["value"].get<int>(), keys(a).at(family) > keys(b).at(family) ? a : b) << text;
        continue;
      }
      ASSERT_EQ(answer["type"], "yes_no");
      const bool value = answer["value"];
      (value ? scene_yes : scene_no)++;
      if (family == "is_tilted") {
        const bool asks_upright = text.find("upright") != std::string::npos || text.find("straight") != std::string::npos;
        EXPECT_EQ(value, (tilt(a) > 15) != asks_upright) << text;
        EXPECT_TRUE(tilt(a) < 5 || tilt(a) > 20) << text;
        continue;
      }
      const bool holds = keys(a).at(family) > keys(b).at(family);
      // The reverse phrasings of each family name the opposite relation.
      static const std::vector<std::string> reverse_words = {"right", "front", "nearer", "below", "lower",
                                                             "smaller", "less", "shorter", "narrower", "thinner",
                                                             "straighter", "upright"};
      bool reverse = false;
      for (const auto& w : reverse_words) reverse = reverse || text.find(w) != std::string::npos;
      EXPECT_EQ(value, holds != reverse) << text;
    }
    EXPECT_LE(std::abs(scene_yes - scene_no), 1) << scene;
    yes += scene_yes;
    no += scene_no;
  }
  for (const char* f : {"left_of", "behind", "above", "bigger", "taller", "wider", "distance", "width_of", "height_of",
                        "depth_of", "tilt_angle"})
    EXPECT_GT(families[f], 0) << f;
  EXPECT_GT(yes, 10);
}

TEST(SynthDataset, RealismKnobsDegradeTheLayersNotTheTruth) {
  SynthOptions clean = SmallOptions(), noisy = SmallOptions();
  noisy.depth_noise_rel = 0.01;
  noisy.depth_scale_error = 0.1;
  noisy.mask_dilate_px = 2;
  const fs::path a = TempDir("clean"), b = TempDir("noisy");
  WriteSynthDataset(a, 2, 9, clean, false, 1);
  WriteSynthDataset(b, 2, 9, noisy, false, 1);
  for (const char* scene : {"scene_0000", "scene_0001"}) {
    const auto ga = ReadJson(a / scene / "gt.json"), gb = ReadJson(b / scene / "gt.json");
    EXPECT_EQ(ga["objects"], gb["objects"]);
    EXPECT_EQ(ga["camera"], gb["camera"]);
    EXPECT_EQ(ReadBytes(a / scene / "questions.jsonl"), ReadBytes(b / scene / "questions.jsonl"));
    EXPECT_EQ(ReadBytes(a / scene / "rgb.png"), ReadBytes(b / scene / "rgb.png"));
    const double factor = gb["depth"]["scale_factor"];
    EXPECT_NE(factor, 1.0);
    EXPECT_NEAR(factor, 1.0, 0.1);
    const cv::Mat da = ReadDepthPng16(a / scene / "depth.png", 0.001), db = ReadDepthPng16(b / scene / "depth.png", 0.001);
    // Same valid pixels; the ratio's mean is the scale factor, its spread the noise.
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int v = 0; v < da.rows; ++v)
      for (int u = 0; u < da.cols; ++u) {
        const float za = da.at<float>(v, u), zb = db.at<float>(v, u);
        EXPECT_EQ(za > 0, zb > 0);
        if (za < 0.5f) continue;  // millimetre rounding dominates close up
        const double r = zb / za;
        sum += r;
        sum2 += r * r;
        ++n;
      }
    ASSERT_GT(n, 1000);
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, factor, 0.002);
    EXPECT_NEAR(sd, 0.01 * factor, 0.003);
    for (size_t id = 0; id < ga["objects"].size(); ++id) {
      for (const char* folder : {"masks", "masks_amodal"}) {
        const std::string file = "obj_" + std::to_string(id) + ".png";
        const cv::Mat ma = ReadMask(a / scene / folder / file), mb = ReadMask(b / scene / folder / file);
        EXPECT_EQ(cv::countNonZero(ma & ~mb), 0) << "dilation lost pixels";
        EXPECT_GT(cv::countNonZero(mb), cv::countNonZero(ma));
      }
    }
  }
  SynthOptions eroded = SmallOptions();
  eroded.mask_erode_px = 1;
  const fs::path c = TempDir("eroded");
  WriteSynthDataset(c, 1, 9, eroded, false, 1);
  const cv::Mat ma = ReadMask(a / "scene_0000/masks/obj_0.png"), mc = ReadMask(c / "scene_0000/masks/obj_0.png");
  EXPECT_EQ(cv::countNonZero(mc & ~ma), 0);
  EXPECT_LT(cv::countNonZero(mc), cv::countNonZero(ma));
}

TEST(SynthDataset, NeverOverwritesFilesItDidNotWrite) {
  const fs::path dir = TempDir("overwrite");
  fs::create_directories(dir);
  { std::ofstream(dir / "notes.txt") << "mine"; }
  EXPECT_THROW(WriteSynthDataset(dir, 1, 1, SmallOptions(), true, 1), Error);
  EXPECT_EQ(ReadBytes(dir / "notes.txt"), "mine");

  const fs::path ours = TempDir("rerun");
  WriteSynthDataset(ours, 2, 1, SmallOptions(), false, 1);
  EXPECT_THROW(WriteSynthDataset(ours, 1, 1, SmallOptions(), false, 1), Error);  // needs --force
  WriteSynthDataset(ours, 1, 2, SmallOptions(), true, 1);
  EXPECT_FALSE(fs::exists(ours / "scene_0001")) << "the old scenes are cleared";
  EXPECT_EQ(ReadJson(ours / "index.json")["seed"], 2);
  { std::ofstream(ours / "keep.txt") << "x"; }  // a user file beside our scenes
  EXPECT_THROW(WriteSynthDataset(ours, 1, 2, SmallOptions(), true, 1), Error);
  EXPECT_TRUE(fs::exists(ours / "keep.txt"));
}

}  // namespace
}  // namespace spatialpin::synth

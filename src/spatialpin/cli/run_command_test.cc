// `spatialpin run` and `spatialpin config --print` as a user runs them, on a
// synth frame: stage folders and manifests, skipping, --from, the report.

#include <unistd.h>

#include <cstdio>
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
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/report/html_check_test.h"
#include "spatialpin/util/file_bytes.h"

namespace {

namespace fs = std::filesystem;
using spatialpin::ReadFileBytes;
using spatialpin::testing::CliResult;
using spatialpin::testing::Quote;
using ::testing::HasSubstr;
using ::testing::Not;

const char* const kStages[] = {"00_input", "01_scene", "02_context", "03_answers", "04_plan", "06_report"};

class RunCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("spatialpin_run_cli_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    std::ofstream(*root_ / "plan.txt") << "Task name: lift over\n"
                                          "1. translate_tar_obj: Move Obj [1] to [0, 0, 15] cm relative to Obj [2]\n";
    const CliResult synth = Run("synth --scenes 1 --seed 3 --min-objects 3 --max-objects 3 --width 320 --height 240 -o " +
                                Quote(*root_ / "synth"));
    first_ = synth.code == 0 ? Run(RunArgs("Is object 1 left of object 2?")) : synth;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  void SetUp() override { ASSERT_EQ(first_.code, 0) << first_.err; }

  static CliResult Run(const std::string& args) { return spatialpin::testing::RunCli(args, *root_); }
  static fs::path Frame() { return *root_ / "synth" / "scene_0000"; }
  static fs::path Out() { return *root_ / "out"; }
  static std::string RunArgs(const std::string& question, const std::string& extra = "") {
    return "run " + Quote(Frame()) + " -o " + Quote(Out()) + " -q " + Quote(question) +
           " -q 'How far is object 1 from object 2?' --plan " + Quote(*root_ / "plan.txt") + " --no-video " + extra;
  }
  // Each stage's manifest bytes and modification time.
  static std::map<std::string, std::pair<std::string, fs::file_time_type>> Manifests() {
    std::map<std::string, std::pair<std::string, fs::file_time_type>> m;
    for (const char* s : kStages) {
      const fs::path p = Out() / s / "manifest.json";
      if (fs::exists(p)) m[s] = {ReadFileBytes(p), fs::last_write_time(p)};
    }
    return m;
  }
  static std::vector<std::string> Changed(const std::map<std::string, std::pair<std::string, fs::file_time_type>>& a,
                                          const std::map<std::string, std::pair<std::string, fs::file_time_type>>& b) {
    std::vector<std::string> changed;
    for (const auto& [stage, v] : a)
      if (b.at(stage) != v) changed.push_back(stage);
    return changed;
  }

  static fs::path* root_;
  static CliResult first_;
};
fs::path* RunCommand::root_ = nullptr;
CliResult RunCommand::first_;

TEST_F(RunCommand, WritesEveryStageAndAWellFormedSelfContainedReport) {
  for (const char* s : kStages) EXPECT_TRUE(fs::exists(Out() / s / "manifest.json")) << s;
  for (const char* f : {"00_input/frame/rgb.png", "01_scene/scene.json", "02_context/context.txt", "02_context/axes.png",
                        "03_answers/answers.json", "04_plan/trajectory.json", "04_plan/frames/frame_0.png", "report.html"})
    EXPECT_TRUE(fs::exists(Out() / f)) << f;
  EXPECT_THAT(first_.out, HasSubstr("run: 6 of 6 stages ran"));
  EXPECT_THAT(first_.out, HasSubstr("report: " + (Out() / "report.html").string()));
  // Progress goes to stderr as plain lines when it is not a terminal.
  EXPECT_THAT(first_.err, HasSubstr("[2/6] scene: started"));
  EXPECT_THAT(first_.err, HasSubstr("[4/6] answers: question 2/2"));
  // The scene stage reports its steps and each object as it starts, with an
  // estimate of the rest from the second object on.
  std::vector<std::string> scene_lines;
  std::istringstream err(first_.err);
  for (std::string line; std::getline(err, line);)
    if (line.starts_with("[2/6] scene: ")) scene_lines.push_back(line.substr(13));
  EXPECT_THAT(scene_lines, ::testing::Contains("perception"));
  EXPECT_THAT(scene_lines, ::testing::Contains(::testing::AllOf(::testing::StartsWith("object 1/3: "),
                                                                ::testing::EndsWith(")"))));
  EXPECT_THAT(scene_lines, ::testing::Contains(::testing::AllOf(::testing::StartsWith("object 3/3: "),
                                                                ::testing::HasSubstr(" s left"))));
  EXPECT_EQ(first_.err.find('\r'), std::string::npos);

  const std::string html = ReadFileBytes(Out() / "report.html");
  EXPECT_EQ(spatialpin::testing::CheckWellFormedHtml(html), "");
  const auto refs = spatialpin::testing::ReferencedPaths(html);
  EXPECT_GE(refs.size(), 5u);
  for (const std::string& r : refs) EXPECT_TRUE(fs::exists(Out() / r)) << r;
  const auto answers = nlohmann::json::parse(ReadFileBytes(Out() / "03_answers" / "answers.json"))["answers"];
  ASSERT_EQ(answers.size(), 2u);
  EXPECT_THAT(html, HasSubstr(answers[1]["geometric"]["answer"].get<std::string>()));
  EXPECT_THAT(html, HasSubstr("animateMotion"));
  const auto manifest = nlohmann::json::parse(ReadFileBytes(Out() / "01_scene" / "manifest.json"));
  EXPECT_THAT(manifest["backend"].get<std::string>(), HasSubstr("depth=sensor"));
  EXPECT_TRUE(manifest["inputs"].contains("00_input/frame"));
}

TEST_F(RunCommand, ReRunsSkipUnchangedStagesAQuestionRerunsAnswersAndFromReruns) {
  const auto before = Manifests();
  const CliResult again = Run(RunArgs("Is object 1 left of object 2?"));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("run: 0 of 6 stages ran, 6 skipped"));
  EXPECT_THAT(again.err, HasSubstr("[2/6] scene: skipped (unchanged)"));
  EXPECT_TRUE(Changed(before, Manifests()).empty());

  const CliResult question = Run(RunArgs("Is object 2 left of object 1?"));
  ASSERT_EQ(question.code, 0) << question.err;
  const auto after_question = Manifests();
  EXPECT_EQ(Changed(before, after_question), (std::vector<std::string>{"03_answers", "06_report"}));
  EXPECT_THAT(ReadFileBytes(Out() / "report.html"), HasSubstr("Is object 2 left of object 1?"));

  const CliResult from = Run(RunArgs("Is object 2 left of object 1?", "--from scene"));
  ASSERT_EQ(from.code, 0) << from.err;
  EXPECT_EQ(Changed(after_question, Manifests()),
            (std::vector<std::string>{"01_scene", "02_context", "03_answers", "04_plan", "06_report"}));
  EXPECT_EQ(nlohmann::json::parse(ReadFileBytes(Out() / "01_scene" / "manifest.json"))["why_run"], "--from scene");
}

TEST_F(RunCommand, ACorruptImageFailsWithOneLineNamingIt) {
  spatialpin::WriteFileAtomic(*root_ / "broken.png", "\x89PNG\r\n\x1a\n not a png");
  const CliResult r = Run("run " + Quote(*root_ / "broken.png") + " -o " + Quote(*root_ / "broken_out"));
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("spatialpin: error: stage input: "));
  EXPECT_THAT(r.err, HasSubstr((*root_ / "broken.png").string()));
  EXPECT_FALSE(fs::exists(*root_ / "broken_out" / "00_input" / "manifest.json"));
  const CliResult bad_from = Run(RunArgs("Is object 1 left of object 2?", "--from tasks"));
  EXPECT_EQ(bad_from.code, 1);
  EXPECT_THAT(bad_from.err, HasSubstr("--from tasks: no such stage"));
}

TEST_F(RunCommand, AnImageWithDepthAndCameraFilesRunsLikeItsFrame) {
  const fs::path out = *root_ / "from_image";
  const CliResult r = Run("run " + Quote(Frame() / "rgb.png") + " --depth " + Quote(Frame() / "depth.png") +
                          " --camera " + Quote(Frame() / "camera.json") + " -o " + Quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"rgb.png", "depth.png", "camera.json"})
    EXPECT_EQ(ReadFileBytes(out / "00_input" / "frame" / f), ReadFileBytes(Frame() / f)) << f;
  // Without boxes the objects are found on the support plane; every stage still runs.
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_FALSE(fs::exists(out / "03_answers"));
}

TEST_F(RunCommand, ConfigPrintShowsTheEffectiveBackendsAndMasksSecrets) {
  const CliResult r = Run("config --print --segmenter grabcut");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["models"]["segmenter"], "grabcut");
  EXPECT_EQ(doc["models"]["depth"], "sensor");
  const CliResult env = Run("config --print --vlm --vlm-model m");
  ASSERT_EQ(env.code, 0) << env.err;
  // The key's value never appears; set/unset does.
  const std::string cmd = "env SPATIALPIN_VLM_API_KEY=sk-very-secret SPATIALPIN_VLM_BASE_URL=http://bob:pw@h:1/v1 " +
                          Quote(SPATIALPIN_CLI) + " config --print --vlm >" + Quote(*root_ / "cfg.out") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string out = ReadFileBytes(*root_ / "cfg.out");
  EXPECT_THAT(out, Not(HasSubstr("sk-very-secret")));
  EXPECT_THAT(out, Not(HasSubstr("bob:pw")));
  const auto masked = nlohmann::json::parse(out);
  EXPECT_EQ(masked["environment"]["SPATIALPIN_VLM_API_KEY"], "set");
  EXPECT_EQ(masked["vlm"]["base_url"], "http://***@h:1/v1");
}

// Opt-in (SPATIALPIN_BROWSER_TESTS=1): the report renders in headless Chromium.
TEST_F(RunCommand, TheReportRendersInHeadlessChromium) {
  const char* opt_in = std::getenv("SPATIALPIN_BROWSER_TESTS");
  if (!opt_in || std::string(opt_in) != "1") GTEST_SKIP() << "set SPATIALPIN_BROWSER_TESTS=1 to render in Chromium";
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "/usr/bin/chromium is absent (apt-get install chromium)";
  const fs::path png = *root_ / "report.png";
  const std::string cmd = "/usr/bin/chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
                          "--window-size=1200,1600 --screenshot=" + Quote(png) + " " +
                          Quote("file://" + (Out() / "report.html").string()) + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const cv::Mat shot = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty());
  cv::Scalar mean, stddev;
  cv::meanStdDev(shot, mean, stddev);
  std::printf("[ screenshot ] %dx%d, per-channel stddev %.1f %.1f %.1f\n", shot.cols, shot.rows, stddev[0], stddev[1],
              stddev[2]);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);  // text, images and maps, not a blank page
}

}  // namespace

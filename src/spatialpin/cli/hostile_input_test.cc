// The hostile inputs of issue 16, each against the built `spatialpin` as a
// user runs it, under a memory limit (RLIMIT_AS via ulimit -v; ASan's
// hard_rss_limit_mb in the sanitized build) and a wall-clock limit, both
// with wide margins: the exit code, the message
// (`spatialpin: error: FILE: field: problem`, never an internal error), and
// that nothing else of the user's was lost. Inputs are generated here.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/file_lock.h"

namespace {

namespace fs = std::filesystem;
using spatialpin::ReadFileBytes;
using spatialpin::testing::CliResult;
using spatialpin::testing::Quote;
using ::testing::HasSubstr;
using ::testing::Not;

#if defined(SPATIALPIN_SANITIZED)
// Its shadow memory needs terabytes of address space, so RLIMIT_AS cannot
// bound it; ASan's own resident-memory cap does instead.
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif

constexpr int kMemoryLimitMb = 3072;  // the bugs took 5-20 GB
constexpr int kTimeLimitS = 120;      // they ran 36 s to forever; these cases take about a second

class HostileInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("spatialpin_hostile_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    setup_ = spatialpin::testing::RunCli(
        "synth --scenes 1 --seed 3 --min-objects 3 --max-objects 3 --width 320 --height 240 -o " + Quote(*root_ / "synth"),
        *root_);
    if (setup_.code == 0)
      setup_ = spatialpin::testing::RunCli("scene " + Quote(Frame()) + " -o " + Quote(*root_ / "scene") +
                                               " --icosphere-level 1 --threads 1",
                                           *root_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  void SetUp() override { ASSERT_EQ(setup_.code, 0) << setup_.err; }

  static fs::path Frame() { return *root_ / "synth" / "scene_0000"; }
  static fs::path Scene() { return *root_ / "scene"; }
  // A copy of the frame to spoil, named after the test.
  static fs::path FrameCopy() {
    const fs::path dir = *root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir);
    fs::copy(Frame(), dir, fs::copy_options::recursive);
    return dir;
  }
  static void Write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

  // `spatialpin <args>` under the limits; `elapsed_s` is its wall time.
  static CliResult Bounded(const std::string& args, double* elapsed_s = nullptr) {
    const std::string limits =
        kAddressSanitizer
            ? fmt::format("export ASAN_OPTIONS=\"${{ASAN_OPTIONS:+$ASAN_OPTIONS:}}hard_rss_limit_mb={}\" && ", kMemoryLimitMb)
            : fmt::format("ulimit -v {} && ", kMemoryLimitMb * 1024);
    const auto start = std::chrono::steady_clock::now();
    // The shell runs the limits, then the binary (RunCli quotes it first, so it is spliced in here).
    const CliResult r = spatialpin::testing::RunCli(args, *root_, limits + fmt::format("timeout -s KILL {} ", kTimeLimitS));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed_s) *elapsed_s = s;
    std::printf("[ bounded  ] %.2f s: spatialpin %s\n", s, args.substr(0, 120).c_str());
    return r;
  }
  // A refusal: exit 1 (2 for a flag CLI11 refuses), one clear message, no internal error, bounded.
  static void ExpectRefused(const CliResult& r, const std::string& what, int code = 1) {
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_THAT(r.err, HasSubstr(what));
    EXPECT_THAT(r.err, Not(HasSubstr("internal error")));
    EXPECT_LT(r.err.size(), 4000u) << "the message is not bounded";
  }

  static fs::path* root_;
  static CliResult setup_;
};
fs::path* HostileInput::root_ = nullptr;
CliResult HostileInput::setup_;

// ---- crashes and denial of service ------------------------------------------

TEST_F(HostileInput, A50KbPlanLineIsRefusedNotASegfault) {
  const fs::path plan = *root_ / "long_line_plan.txt";
  Write(plan, "rotate_self(1, z, " + std::string(50000, '5') + ")\n");
  const CliResult r = Bounded("plan " + Quote(Scene()) + " --plan " + Quote(plan) + " -o " + Quote(*root_ / "p1") + " --no-video");
  ExpectRefused(r, "spatialpin: error: " + plan.string() + ": the plan line 1 is 50019 bytes long (limit 4096)");
}

TEST_F(HostileInput, A100KbQuestionIsRefusedQuicklyWithAShortMessage) {
  std::string question = "How far apart are";
  while (question.size() < 100000) question += " the";
  Write(*root_ / "question.txt", question + "?");
  const CliResult r = Bounded("ask " + Quote(Scene()) + " -q \"$(cat " + Quote(*root_ / "question.txt") + ")\"");
  ExpectRefused(r, "is 100002 bytes long (limit 2000)");
}

TEST_F(HostileInput, AnEmptyQuestionIsAnError) {
  ExpectRefused(Bounded("ask " + Quote(Scene()) + " -q ''"), "question: is empty");
}

TEST_F(HostileInput, A16BitIndexMaskWith65535IdsIsRefusedNamingTheFile) {
  const fs::path f = FrameCopy();
  fs::remove_all(f / "masks");
  fs::create_directories(f / "masks");
  cv::Mat index(240, 320, CV_16U);
  for (int i = 0; i < index.rows * index.cols; ++i) index.at<uint16_t>(i / 320, i % 320) = static_cast<uint16_t>(i % 65536);
  cv::imwrite((f / "masks" / "index.png").string(), index);
  const CliResult r = Bounded("scene " + Quote(f) + " -o " + Quote(*root_ / "s_index") + " --icosphere-level 1");
  ExpectRefused(r, (f / "masks" / "index.png").string() + ": index mask holds 65535 object ids; at most 256");
}

TEST_F(HostileInput, AThousandBoxesAreRefusedBeforeAnyWork) {
  const fs::path f = FrameCopy();
  std::string json = "[";
  for (int i = 0; i < 1000; ++i) json += fmt::format("{}{{\"id\": {}, \"box\": [1, 1, 5, 5]}}", i ? "," : "", i);
  Write(f / "objects.json", json + "]");
  double s = 0;
  const CliResult r = Bounded("scene " + Quote(f) + " -o " + Quote(*root_ / "s_boxes") + " --icosphere-level 1", &s);
  ExpectRefused(r, (f / "objects.json").string() + ": lists 1000 objects; at most 256 objects per frame");
}

TEST_F(HostileInput, A200MbMeshFailsItsObjectBeforeAnyByteIsReadAndTheOthersAreKept) {
  const fs::path f = FrameCopy();
  fs::remove(f / "meshes" / "obj_1.ply");
  std::ofstream(f / "meshes" / "obj_1.obj").close();
  fs::resize_file(f / "meshes" / "obj_1.obj", 200u << 20);  // sparse: no 200 MB written
  const CliResult r = Bounded("scene " + Quote(f) + " -o " + Quote(*root_ / "s_huge_mesh") + " --icosphere-level 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("2 of 3 objects reconstructed"));
  EXPECT_THAT(r.out, HasSubstr((f / "meshes" / "obj_1.obj").string() + ": mesh file is 200 MB; at most 128 MB is read"));
}

TEST_F(HostileInput, ADegenerateMeshIsNamedNotReportedAsNanFocalLengths) {
  const fs::path f = FrameCopy();
  fs::remove(f / "meshes" / "obj_1.ply");
  Write(f / "meshes" / "obj_1.obj", "v 0.1 0.1 0.1\nv 0.1 0.1 0.1\nv 0.1 0.1 0.1\nf 1 2 3\n");
  const CliResult r = Bounded("scene " + Quote(f) + " -o " + Quote(*root_ / "s_degenerate") + " --icosphere-level 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr((f / "meshes" / "obj_1.obj").string() + ": mesh is degenerate"));
  EXPECT_THAT(r.out + r.err, Not(HasSubstr("nan")));
}

TEST_F(HostileInput, AGoal1000KmAwayIsRefusedNotPlannedForever) {
  const fs::path plan = *root_ / "far_plan.txt";
  Write(plan, "translate_tar_obj(1, 2, [100000000, 0, 0])\n");
  const CliResult r = Bounded("plan " + Quote(Scene()) + " --plan " + Quote(plan) + " -o " + Quote(*root_ / "p_far") + " --no-video");
  ExpectRefused(r, "spatialpin: error: plan: step 1 (translate_tar_obj): the goal (");
  EXPECT_THAT(r.err, HasSubstr("m is more than 2 m outside the scene's bounds"));
}

TEST_F(HostileInput, ASubMillisecondVlmTimeoutIsRefused) {
  const CliResult r = Bounded("scene " + Quote(Frame()) + " -o " + Quote(*root_ / "s_vlm") +
                              " --vlm --vlm-base-url http://127.0.0.1:9 --vlm-model m --vlm-timeout 0.0004");
  ExpectRefused(r, "--vlm-timeout", 2);
  EXPECT_THAT(r.err, HasSubstr("0.0004"));
}

TEST_F(HostileInput, ServingBeyondLoopbackWarnsThatThereIsNoAuthentication) {
  const fs::path err = *root_ / "serve_any.err";
  spatialpin::testing::CliProcess server({"serve", "--host", "0.0.0.0", "--port", "0", "--quiet"}, err);
  ASSERT_TRUE(server.started());
  EXPECT_THAT(server.ReadLine(), HasSubstr("listening on http://0.0.0.0:"));
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
  EXPECT_THAT(ReadFileBytes(err), HasSubstr("warning: listening on 0.0.0.0, not loopback: the server has no authentication"));
  const fs::path quiet = *root_ / "serve_loopback.err";
  spatialpin::testing::CliProcess local({"serve", "--port", "0", "--quiet"}, quiet);
  EXPECT_THAT(local.ReadLine(), HasSubstr("listening on http://127.0.0.1:"));
  local.Signal(SIGTERM);
  EXPECT_EQ(local.Wait(), 0);
  EXPECT_THAT(ReadFileBytes(quiet), Not(HasSubstr("warning")));
}

// ---- lost or corrupted data ---------------------------------------------------

TEST_F(HostileInput, RunIntoAFolderInsideItsInputIsRefusedBeforeWriting) {
  const fs::path f = FrameCopy();
  const CliResult r = Bounded("run " + Quote(f) + " -o " + Quote(f / "out") + " --no-video");
  ExpectRefused(r, "the output folder is inside the input frame folder");
  EXPECT_FALSE(fs::exists(f / "out"));
}

TEST_F(HostileInput, RunForceKeepsTheUsersOwnFiles) {
  const fs::path out = *root_ / "users_folder";
  fs::create_directories(out / "01_scene");
  fs::create_directories(out / "03_answers");
  Write(out / "01_scene" / "chapter1.tex", "my thesis");
  Write(out / "03_answers" / "mine.txt", "my answers");
  const CliResult r = Bounded("run " + Quote(Frame()) + " -o " + Quote(out) + " --force --no-video -q 'How far is object 1 from object 2?' --icosphere-level 1");
  ExpectRefused(r, (out / "01_scene" / "chapter1.tex").string() + ": no manifest of an earlier run lists it");
  EXPECT_EQ(ReadFileBytes(out / "01_scene" / "chapter1.tex"), "my thesis");
  EXPECT_EQ(ReadFileBytes(out / "03_answers" / "mine.txt"), "my answers");
  Write(out / "report.html", "my report");
  fs::remove(out / "01_scene" / "chapter1.tex");
  const CliResult again = Bounded("run " + Quote(Frame()) + " -o " + Quote(out) + " --force --no-video --icosphere-level 1");
  ExpectRefused(again, (out / "report.html").string() + ": exists and no earlier run's report stage wrote it");
  EXPECT_EQ(ReadFileBytes(out / "report.html"), "my report");
}

TEST_F(HostileInput, ASecondBatchOnTheSameFolderIsRefusedAndOtherQuestionsRedoTheFrame) {
  const fs::path out = *root_ / "b_twice";
  const std::string batch = "batch " + Quote(*root_ / "synth") + " -o " + Quote(out) + " --icosphere-level 1 ";
  const CliResult first = Bounded(batch + "-q 'How far apart are object 0 and object 1?'");
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string summary = ReadFileBytes(out / "summary.jsonl");
  const std::string answers = ReadFileBytes(out / "scene_0000" / "answers.jsonl");
  {
    // The first run still holding OUT: the second once wrote a summary saying every frame failed.
    const spatialpin::FileLock running(out / ".summary.jsonl.lock", "spatialpin batch (the first run)");
    ExpectRefused(Bounded(batch + "-q 'How far apart are object 0 and object 1?'"), "another run is writing this folder");
    EXPECT_EQ(ReadFileBytes(out / "summary.jsonl"), summary);
  }
  // Resumed with another question: the frame is redone, not kept with the old answers.
  const CliResult other = Bounded(batch + "-q 'How tall is object 2?'");
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_THAT(other.out, HasSubstr("(0 finished earlier)"));
  const std::string redone = ReadFileBytes(out / "scene_0000" / "answers.jsonl");
  EXPECT_NE(redone, answers);
  EXPECT_THAT(redone, HasSubstr("How tall is object 2?"));
  EXPECT_THAT(redone, Not(HasSubstr("How far apart")));
}

TEST_F(HostileInput, ASceneOverAnOlderOneLeavesNoStaleMesh) {
  const fs::path out = *root_ / "s_stale";
  const CliResult older = Bounded("scene " + Quote(Frame()) + " -o " + Quote(out) + " --icosphere-level 1");
  ASSERT_EQ(older.code, 0) << older.err;
  fs::copy_file(out / "meshes" / "obj_0.ply", out / "meshes" / "obj_7.ply");  // as an older scene left it
  Write(out / "meshes" / "notes.txt", "mine");
  const CliResult r = Bounded("scene " + Quote(Frame()) + " -o " + Quote(out) + " --icosphere-level 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "meshes" / "obj_7.ply"));
  EXPECT_TRUE(fs::exists(out / "meshes" / "obj_0.ply"));
  EXPECT_EQ(ReadFileBytes(out / "meshes" / "notes.txt"), "mine");
}

TEST_F(HostileInput, NonUtf8QuestionsAreRefusedBeforeAnyWork) {
  const std::string bad = "-q \"$(printf 'How far is object 1 from object 2\\377?')\"";
  for (const std::string command : {"ask " + Quote(Scene()) + " --json", "ask " + Quote(Scene()),
                                    "batch " + Quote(*root_ / "synth") + " -o " + Quote(*root_ / "b_utf8"),
                                    "run " + Quote(Frame()) + " -o " + Quote(*root_ / "r_utf8")}) {
    const CliResult r = Bounded(command + " " + bad);
    ExpectRefused(r, "is not UTF-8", 2);
    EXPECT_THAT(r.err, HasSubstr("-q"));
  }
  EXPECT_FALSE(fs::exists(*root_ / "r_utf8"));
}

TEST_F(HostileInput, ASymlinkedFolderInAFrameIsNotCopied) {
  const fs::path f = FrameCopy();
  fs::create_directories(*root_ / "unrelated" / "deep");
  Write(*root_ / "unrelated" / "deep" / "big.bin", std::string(200000, 'x'));
  fs::create_directory_symlink(*root_ / "unrelated", f / "linked");
  const fs::path out = *root_ / "r_symlink";
  const CliResult r = Bounded("run " + Quote(f) + " -o " + Quote(out) + " --no-video --icosphere-level 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "00_input" / "frame" / "rgb.png"));
  EXPECT_FALSE(fs::exists(out / "00_input" / "frame" / "linked"));
}

// ---- secrets ------------------------------------------------------------------

TEST_F(HostileInput, AFileBaseUrlIsRefused) {
  const CliResult r = Bounded("ask " + Quote(Scene()) + " -q 'Is object 1 left of object 2?' --answerer vlm --vlm-base-url file:///etc --vlm-model m");
  ExpectRefused(r, "must start with http:// or https://");
  EXPECT_THAT(r.err, Not(HasSubstr("root:")));
}

// ---- unclear errors -------------------------------------------------------------

TEST_F(HostileInput, HugeNumbersInPlansAreClearErrors) {
  const fs::path plan = *root_ / "digits_plan.txt";
  Write(plan, "rotate_self(1, z, " + std::string(400, '9') + ")\n");
  ExpectRefused(Bounded("plan " + Quote(Scene()) + " --plan " + Quote(plan) + " -o " + Quote(*root_ / "p_digits") + " --no-video"),
                "spatialpin: error: " + plan.string() + " line 1: number: '9999");
  Write(plan, "rotate_self(Obj [99999999999999999999], z, 30)\n");
  ExpectRefused(Bounded("plan " + Quote(Scene()) + " --plan " + Quote(plan) + " -o " + Quote(*root_ / "p_id") + " --no-video"),
                plan.string() + " line 1: object id: '99999999999999999999' is not a number in range");
}

TEST_F(HostileInput, OutOfRangeCameraAndBoxValuesNameTheFileAndField) {
  const fs::path f = FrameCopy();
  const auto scene = [&] { return Bounded("scene " + Quote(f) + " -o " + Quote(*root_ / "s_camera") + " --icosphere-level 1"); };
  const fs::path camera = f / "camera.json";
  Write(camera, R"({"K": [[1e999, 0, 160], [0, 300, 120], [0, 0, 1]], "width": 320, "height": 240})");
  ExpectRefused(scene(), camera.string() + ": not valid JSON");
  Write(camera, R"({"fov_v_deg": 60, "width": 2e9, "height": 240})");
  ExpectRefused(scene(), camera.string() + ": \"width\" must be an integer from 1 to 65536");
  Write(camera, R"({"fov_v_deg": 60, "width": 9999999999, "height": 240})");
  ExpectRefused(scene(), camera.string() + ": \"width\" must be an integer from 1 to 65536, got 9999999999");
  Write(camera, R"({"fov_v_deg": 1e-300, "width": 320, "height": 240})");
  ExpectRefused(scene(), camera.string() + ": \"fov_v_deg\" must be a number from 0.1 to 179.9");
  Write(camera, R"({"fov_v_deg": 60, "width": 320, "height": 240, "depth_scale_m": 1e300})");
  ExpectRefused(scene(), camera.string() + ": \"depth_scale_m\" must be a number from 1e-09 to 10");
  fs::remove(camera);
  Write(f / "objects.json", R"([{"id": 1, "box": [0, 0, 4294967296, 10]}])");
  ExpectRefused(scene(), (f / "objects.json").string() + ": field '[0].box' must be [x, y, w, h] in pixels");
}

}  // namespace

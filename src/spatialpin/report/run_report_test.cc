#include "spatialpin/report/run_report.h"

#include <cmath>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "spatialpin/report/html_check_test.h"
#include "spatialpin/report/html_escape.h"
#include "spatialpin/report/scene_svg.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

SceneObject Box(int id, const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                double yaw_rad) {
  SceneObject o;
  o.id = id;
  o.name = name;
  o.ok = true;
  o.world_from_object = Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())), centre);
  o.size_m = size;
  o.mesh_source = "given";
  return o;
}

Scene TwoBoxes() {
  Scene s;
  s.frame_source = "support-plane";
  s.camera = PinholeCamera::FromVerticalFov(0.9, 60, 40);
  s.objects.push_back(Box(0, "mug <red>", {-0.1, 1.0, 0.05}, {0.1, 0.08, 0.1}, 0));
  s.objects.push_back(Box(1, "box & lid", {0.15, 1.2, 0.1}, {0.2, 0.1, 0.2}, M_PI / 4));
  SceneObject failed;
  failed.id = 2;
  failed.name = "plate";
  failed.failure_reason = "mask has 3 pixels";
  s.objects.push_back(failed);
  s.scene_max_m = {0.5, 1.5, 0.3};
  return s;
}

TEST(HtmlEscape, EscapesMarkupAndReplacesInvalidUtf8) {
  EXPECT_EQ(HtmlEscape("<a href=\"x\">Tom & 'Jerry'</a>"),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; &#39;Jerry&#39;&lt;/a&gt;");
  EXPECT_EQ(HtmlEscape("caf\xC3\xA9 \xFF\x01"), "caf\xC3\xA9 \xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(HtmlEscape("line\nnext\t"), "line\nnext\t");
}

TEST(SceneSvg, FootprintsAreTheRotatedBoxesScaledToTheMap) {
  Scene scene;
  scene.objects.push_back(Box(0, "a", {0, 1, 0}, {0.2, 0.2, 0.1}, M_PI / 4));
  const auto corners = BoxCorners(scene.objects[0]);
  ASSERT_EQ(corners.size(), 8u);
  double max_x = -1;
  for (const auto& c : corners) max_x = std::max(max_x, c.x());
  EXPECT_NEAR(max_x, 0.1 * std::sqrt(2.0), 1e-12);  // a square turned 45° reaches half its diagonal
  const std::string svg = TopDownSvg(scene);
  EXPECT_EQ(spatialpin::testing::CheckWellFormedHtml(svg), "");
  // A square turned 45° projects to 4 hull points (a diamond), the camera is a circle.
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(svg, r, std::regex("<polygon points=\"([^\"]*)\""));
    return r;
  }();
  ASSERT_FALSE(m.empty());
  const std::string points = m[1];
  EXPECT_EQ(std::count(points.begin(), points.end(), ','), 4);
  EXPECT_THAT(svg, Not(HasSubstr("animateMotion")));
  MapPath path{0, {{0, 1, 0}, {0, 1, 0.2}, {0.2, 1, 0.2}}, 2.0};
  EXPECT_THAT(TopDownSvg(scene, path), HasSubstr("animateMotion dur=\"2.00s\""));
  EXPECT_EQ(spatialpin::testing::CheckWellFormedHtml(SideViewSvg(scene, path)), "");
}

TEST(HtmlCheck, FindsWhatIsBroken) {
  using spatialpin::testing::CheckWellFormedHtml;
  EXPECT_EQ(CheckWellFormedHtml("<html><body><p>a &amp; b<br/><img src=\"x\"></p></body></html>"), "");
  EXPECT_THAT(CheckWellFormedHtml("<html><p><b>x</p></b></html>"), HasSubstr("</p> closes <b>"));
  EXPECT_THAT(CheckWellFormedHtml("<html><p>a & b</p></html>"), HasSubstr("bare '&'"));
  EXPECT_THAT(CheckWellFormedHtml("<html><p class=x>a</p></html>"), HasSubstr("unquoted"));
  EXPECT_THAT(CheckWellFormedHtml("<html><p>a < b</p></html>"), HasSubstr("stray '<'"));
  EXPECT_THAT(CheckWellFormedHtml("<html><div>"), HasSubstr("unclosed <div>"));
}

class RunReport : public spatialpin::testing::TempDirTest {
 protected:
  // A run folder as `spatialpin run` lays it out, written by hand.
  std::vector<ReportStage> MakeRun() {
    const fs::path frame = dir_ / "00_input" / "frame";
    fs::create_directories(frame / "masks");
    WriteRgb(frame / "rgb.png", cv::Mat(40, 60, CV_8UC3, cv::Scalar(10, 20, 30)));
    WriteMask(frame / "masks" / "obj_0.png", cv::Mat(40, 60, CV_8U, cv::Scalar(255)));
    const fs::path scene = dir_ / "01_scene";
    fs::create_directories(scene / "segmentation" / "occluded");
    WriteSceneJson(TwoBoxes(), scene / "scene.json");
    WriteMask(scene / "segmentation" / "occluded" / "obj_0.png", cv::Mat(40, 60, CV_8U, cv::Scalar(255)));
    const fs::path context = dir_ / "02_context";
    fs::create_directories(context);
    WriteFileAtomic(context / "context.txt", "Obj 0 <script>alert(1)</script> & more\n");
    WriteRgb(context / "axes.png", cv::Mat(40, 60, CV_8UC3, cv::Scalar(0)));
    const fs::path answers = dir_ / "03_answers";
    fs::create_directories(answers);
    WriteJsonFileAtomic(answers / "answers.json",
                        {{"answers",
                          {{{"question", "Is the <mug> left of the box?"},
                            {"geometric", {{"answer", "Yes."}, {"evidence", "x: -10.0 cm < 15.0 cm"}, {"template", "left_of"}}}},
                           {{"question", "How tall is the plate?"}, {"geometric", {{"error", "object 2 failed"}}}}}}});
    const fs::path plan = dir_ / "04_plan";
    fs::create_directories(plan / "frames");
    WriteJsonFileAtomic(plan / "plan.json", {{"task_name", "lift"}, {"manipulating_object", 0},
                                             {"steps", {{{"op", "translate_tar_obj"}, {"object", 0}}}}});
    nlohmann::json poses = nlohmann::json::array();
    for (int i = 0; i <= 4; ++i) poses.push_back({{"t_s", i * 0.5}, {"position_m", {-0.1 + 0.05 * i, 1.0, 0.05 + 0.02 * i}}});
    WriteJsonFileAtomic(plan / "trajectory.json", {{"object", 0}, {"duration_s", 2.0}, {"poses", poses}});
    WriteRgb(plan / "frames" / "frame_0.png", cv::Mat(40, 60, CV_8UC3, cv::Scalar(0)));
    WriteFileAtomic(plan / "video.mp4", "not really a video");
    std::vector<ReportStage> stages;
    for (const auto& [name, dir] : std::vector<std::pair<std::string, fs::path>>{
             {"input", dir_ / "00_input"}, {"scene", scene}, {"context", context}, {"answers", answers}, {"plan", plan}}) {
      WriteJsonFileAtomic(dir / "manifest.json", {{"stage", name},
                                                  {"backend", name == "scene" ? "depth=sensor <x>" : "b"},
                                                  {"elapsed_s", 1.25},
                                                  {"started_utc", "2026-01-01T00:00:00Z"},
                                                  {"why_run", "no manifest"},
                                                  {"parameters", {{"q", "a<b"}}},
                                                  {"inputs", {{"00_input/frame", std::string(64, 'a')}}}});
      stages.push_back({name, dir});
    }
    return stages;
  }
};

TEST_F(RunReport, IsWellFormedEscapedAndReferencesOnlyFilesThatExist) {
  const auto stages = MakeRun();
  WriteRunReport(dir_, stages);
  const std::string html = ReadFileBytes(dir_ / "report.html");
  EXPECT_EQ(spatialpin::testing::CheckWellFormedHtml(html), "");
  const auto refs = spatialpin::testing::ReferencedPaths(html);
  EXPECT_GE(refs.size(), 7u);  // rgb, mask, occluded, axes, frame, video (src + href)
  for (const std::string& r : refs) {
    EXPECT_FALSE(fs::path(r).is_absolute()) << r;
    EXPECT_TRUE(fs::exists(dir_ / r)) << r;
  }
  EXPECT_THAT(html, Not(HasSubstr("<script>")));
  EXPECT_THAT(html, HasSubstr("&lt;script&gt;alert(1)&lt;/script&gt; &amp; more"));
  EXPECT_THAT(html, HasSubstr("Is the &lt;mug&gt; left of the box?"));
  EXPECT_THAT(html, HasSubstr("mug &lt;red&gt;"));
  // The objects table in cm and degrees: object 1's centre and size.
  EXPECT_THAT(html, HasSubstr("[15.0, 120.0, 10.0]"));
  EXPECT_THAT(html, HasSubstr("20.0 × 10.0 × 20.0"));
  EXPECT_THAT(html, HasSubstr("not reconstructed: mask has 3 pixels"));
  EXPECT_THAT(html, HasSubstr("object 2 failed"));
  // Four maps (scene top-down and side, plan top-down and side); the plan's carry the path.
  size_t svgs = 0;
  for (size_t i = html.find("<svg"); i != std::string::npos; i = html.find("<svg", i + 1)) ++svgs;
  EXPECT_EQ(svgs, 4u);
  size_t motions = 0;
  for (size_t i = html.find("<animateMotion"); i != std::string::npos; i = html.find("<animateMotion", i + 1)) ++motions;
  EXPECT_EQ(motions, 2u);
  // Timings and provenance from the manifests.
  EXPECT_THAT(html, HasSubstr("depth=sensor &lt;x&gt;"));
  EXPECT_THAT(html, HasSubstr("1.25"));
  EXPECT_THAT(html, HasSubstr("aaaaaaaaaaaa"));
}

TEST_F(RunReport, LeavesOutSectionsWhoseStagesDidNotRun) {
  auto stages = MakeRun();
  stages.resize(3);  // input, scene, context
  const std::string html = RenderRunReport(dir_, stages);
  EXPECT_EQ(spatialpin::testing::CheckWellFormedHtml(html), "");
  EXPECT_THAT(html, Not(HasSubstr("<h2>Questions")));
  EXPECT_THAT(html, Not(HasSubstr("<h2>Plan")));
  EXPECT_THAT(html, HasSubstr("<h2>Scene"));
}

TEST_F(RunReport, AnUnreadableSceneFileIsAnErrorNamingIt) {
  auto stages = MakeRun();
  WriteFileAtomic(dir_ / "01_scene" / "scene.json", "{not json");
  EXPECT_THAT(spatialpin::testing::ErrorOf([&] { RenderRunReport(dir_, stages); }), HasSubstr("scene.json"));
}

}  // namespace
}  // namespace spatialpin

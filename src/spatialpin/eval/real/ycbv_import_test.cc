// The YCB-V converter on the real sample in ../shared/data/real/ (absent in a
// user's clone: the tests then skip with a message).
#include "spatialpin/eval/real/ycbv_import.h"

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/eval/scene_eval/scene_eval.h"
#include "spatialpin/geometry/obb.h"
#include "spatialpin/scene/reconstruct.h"

namespace spatialpin::real {
namespace {

namespace fs = std::filesystem;

const fs::path kSrc = fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real" / "ycbv-scene50-im629";

// Imports into a fresh temp folder and returns the frame folder.
fs::path ImportToTemp(const std::string& tag) {
  const fs::path out = fs::temp_directory_path() / ("sp_real_ycbv_" + tag);
  fs::remove_all(out);
  WriteImportedFrames(ImportYcbv(kSrc), out);
  return out / "ycbv_000629";
}

const GtObject& Find(const GtScene& gt, int id) {
  const auto it = std::find_if(gt.objects.begin(), gt.objects.end(), [&](const GtObject& o) { return o.id == id; });
  if (it == gt.objects.end()) throw std::runtime_error("no GT object " + std::to_string(id));
  return *it;
}

#define SKIP_WITHOUT_DATA() \
  if (!fs::exists(kSrc)) GTEST_SKIP() << kSrc << " is absent (../shared is not part of a user's clone)"

TEST(YcbvImport, WritesALoadableFrameAndGroundTruthTheEvaluatorReads) {
  SKIP_WITHOUT_DATA();
  const fs::path dir = ImportToTemp("load");
  const Frame f = LoadFrame(dir);
  EXPECT_EQ(f.rgb.size(), cv::Size(640, 480));
  ASSERT_TRUE(f.camera);
  EXPECT_DOUBLE_EQ(f.camera->fx, 1066.778);
  EXPECT_DOUBLE_EQ(f.camera->cy, 241.3109);
  ASSERT_EQ(f.objects.size(), 2u);
  for (int id : {2, 5}) {
    EXPECT_TRUE(f.masks.count(id) && f.amodal_masks.count(id) && f.mesh_paths.count(id)) << id;
    EXPECT_LE(cv::countNonZero(f.masks.at(id)), cv::countNonZero(f.amodal_masks.at(id))) << id;
  }
  // 0.1 mm units survive the round trip: the depth under the box's centre
  // pixel (370, 147) is its front face, between the nearest corner (z 0.891 m)
  // and the 1.028 m centre.
  const float z = f.depth_m.at<float>(147, 370);
  EXPECT_GT(z, 0.88f);
  EXPECT_LT(z, 1.03f);

  const GtScene gt = ReadGroundTruth(dir / "gt.json");
  const GtObject& box = Find(gt, 2);
  // models_info.json: 71.73 x 163.977 x 213.486 mm, centred on the model origin.
  EXPECT_NEAR(box.size_m.x(), 0.07173, 1e-6);
  EXPECT_NEAR(box.size_m.y(), 0.163977, 1e-6);
  EXPECT_NEAR(box.size_m.z(), 0.213486, 1e-6);
  EXPECT_NEAR((box.center_camera - Eigen::Vector3d(0.0552, -0.0913, 1.0283)).norm(), 0, 1e-5);
  ASSERT_TRUE(box.camera_from_object_rotation);
  EXPECT_NEAR((*box.camera_from_object_rotation)(1, 1), 0.894913520662461, 1e-6);
  ASSERT_TRUE(box.tilt_deg);  // from the fitted table; the box stands on it
  EXPECT_LT(*box.tilt_deg, 10.0);
  EXPECT_EQ(Find(gt, 5).name, "mustard bottle");
}

TEST(YcbvImport, GroundTruthPoseProjectsOntoTheMasks) {
  SKIP_WITHOUT_DATA();
  const std::vector<ImportedFrame> frames = ImportYcbv(kSrc);
  ASSERT_EQ(frames.size(), 1u);
  const ImportedFrame& f = frames[0];
  const GtBox& gt = f.boxes.at(0);
  ASSERT_EQ(gt.id, 2);
  const PinholeCamera& cam = *f.frame.camera;
  const Eigen::Vector2d c = cam.Project(gt.camera_from_box.translation);
  EXPECT_TRUE(f.frame.masks.at(2).at<uchar>(cvRound(c.y()), cvRound(c.x())));
  // The amodal mask is a render of the mesh under the GT pose, so it spans
  // the projected box, short of it by the mesh's rounded edges and corners
  // (measured 7-8 px, i.e. 7 mm at 1 m).
  const OrientedBox box{gt.camera_from_box.translation, gt.camera_from_box.RotationMatrix(), gt.size_m};
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const Eigen::Vector3d& p : box.Corners()) {
    const Eigen::Vector2d uv = cam.Project(p);
    u0 = std::min(u0, uv.x()), v0 = std::min(v0, uv.y()), u1 = std::max(u1, uv.x()), v1 = std::max(v1, uv.y());
  }
  const cv::Rect r = cv::boundingRect(f.frame.amodal_masks.at(2));
  EXPECT_GE(r.x, u0 - 1);
  EXPECT_GE(r.y, v0 - 1);
  EXPECT_LE(r.x + r.width - 1, u1 + 1);
  EXPECT_LE(r.y + r.height - 1, v1 + 1);
  EXPECT_LT(r.x - u0, 10);
  EXPECT_LT(r.y - v0, 10);
  EXPECT_LT(u1 - (r.x + r.width - 1), 10);
  EXPECT_LT(v1 - (r.y + r.height - 1), 10);
}

TEST(YcbvImport, CrackerBoxReconstructsWithinTwoCentimetresAndTenPercent) {
  SKIP_WITHOUT_DATA();
  const fs::path dir = ImportToTemp("e2e");
  Frame frame = LoadFrame(dir);
  frame.objects.erase(std::remove_if(frame.objects.begin(), frame.objects.end(),
                                     [](const FrameObject& o) { return o.id != 2; }),
                      frame.objects.end());
  ReconstructOptions opt;
  opt.seed = 1;
  const Scene scene = ReconstructScene(frame, opt);
  SceneEvalReport report;
  GtScene gt = ReadGroundTruth(dir / "gt.json");
  gt.objects.erase(std::remove_if(gt.objects.begin(), gt.objects.end(), [](const GtObject& o) { return o.id != 2; }),
                   gt.objects.end());
  EvaluateScene(gt, &scene, report);
  ASSERT_EQ(report.objects.size(), 1u);
  const ObjectEval& e = report.objects[0];
  ASSERT_EQ(e.status, "ok") << e.reason;
  EXPECT_LE(e.center_err_m, 0.02);
  for (int k = 0; k < 3; ++k) EXPECT_LE(e.size_rel_err[k], 0.10) << "sorted axis " << k;
}

}  // namespace
}  // namespace spatialpin::real

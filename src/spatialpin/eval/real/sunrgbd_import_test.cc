#include "spatialpin/eval/real/sunrgbd_import.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/eval/scene_eval/scene_eval.h"
#include "spatialpin/geometry/obb.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::real {
namespace {

namespace fs = std::filesystem;

const fs::path kSrc = fs::path(SPATIALPIN_SOURCE_DIR) / ".." / "shared" / "data" / "real" / "sunrgbd-4frames";

fs::path WriteText(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

TEST(SunrgbdImport, CalibIsColumnMajorAndThePrincipalPointBecomesZeroBased) {
  // Rtilt = identity; K column-major: fx, 0, 0, 0, fy, 0, cx, cy, 1 (1-based).
  const SunrgbdCalib c = ReadSunrgbdCalib(WriteText("sp_sun_calib.txt", "1 0 0 0 1 0 0 0 1\n500 0 0 0 510 0 321 241 1\n"));
  const PinholeCamera cam = c.Camera(640, 480);
  EXPECT_DOUBLE_EQ(cam.fx, 500);
  EXPECT_DOUBLE_EQ(cam.fy, 510);
  EXPECT_DOUBLE_EQ(cam.cx, 320);
  EXPECT_DOUBLE_EQ(cam.cy, 240);
  // Upright (x right, y forward, z up) to OpenCV (x right, y down, z forward).
  EXPECT_TRUE(c.CameraFromUpright().isApprox((Eigen::Matrix3d() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished()));
  EXPECT_TRUE(c.UpCamera().isApprox(Eigen::Vector3d(0, -1, 0)));
}

TEST(SunrgbdImport, MalformedCalibNamesTheFileAndLine) {
  const fs::path p = WriteText("sp_sun_bad_calib.txt", "1 0 0 0 1 0 0 0 1\n500 0 0 0 510 0 321 241\n");
  try {
    ReadSunrgbdCalib(p);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ": line 2 (K): expected 9 numbers"), std::string::npos) << e.what();
  }
  const fs::path q = WriteText("sp_sun_bad_label.txt", "bed 1 2 3 4 5 6 7 8 9 x 1 0\n");
  EXPECT_THROW(ReadSunrgbdLabels(q), Error);
}

TEST(SunrgbdImport, OracleMaskIsTheBoxFaceOnAFlatDepthWithTheBottomTrimmed) {
  // Rtilt = I, camera f = 100 on a 201x201 image looking at a wall 2 m away;
  // a 1 m cube centred on it. Camera X = (u - 100) * 2 / 100, Y likewise.
  SunrgbdCalib calib;
  const PinholeCamera cam = PinholeCamera::FromK((Eigen::Matrix3d() << 100, 0, 100, 0, 100, 100, 0, 0, 1).finished(), 201, 201);
  SunrgbdBox box;
  box.center_upright = {0, 2, 0};
  box.half_size = {0.5, 0.5, 0.5};
  const cv::Mat depth(201, 201, CV_32F, cv::Scalar(2.0f));
  const std::vector<cv::Mat> masks = OracleMasks({box}, calib, cam, depth, 0.03, 0.03);
  ASSERT_EQ(masks.size(), 1u);
  // |X| <= 0.53: u in [74, 126]; up = -Y in [-0.47, 0.53]: v in [74, 123].
  EXPECT_EQ(cv::boundingRect(masks[0]), cv::Rect(74, 74, 53, 50));
  EXPECT_EQ(masks[0].at<uchar>(100, 100), 255);
  EXPECT_EQ(masks[0].at<uchar>(125, 100), 0);
}

#define SKIP_WITHOUT_DATA() \
  if (!fs::exists(kSrc)) GTEST_SKIP() << kSrc << " is absent (../shared is not part of a user's clone)"

TEST(SunrgbdImport, BoxesMatchTheDerivedCameraFrameBoxesAndSitOnTheirDepth) {
  SKIP_WITHOUT_DATA();
  const fs::path derived = kSrc / "derived" / "boxes_gt.json";
  const nlohmann::json doc = ReadJsonFile(derived);
  const std::vector<ImportedFrame> frames = ImportSunrgbd(kSrc);
  ASSERT_EQ(frames.size(), 4u);
  int near_depth = 0, boxes = 0;
  for (const ImportedFrame& f : frames) {
    const JsonAt d = JsonAt(doc, derived.string())[f.name.substr(8)];
    const PinholeCamera& cam = *f.frame.camera;
    EXPECT_TRUE(cam.K().isApprox(d["K_0based"].Matrix(3, 3))) << f.name;
    EXPECT_NEAR(cam.cx, 364, 1e-12);
    EXPECT_NEAR(cam.cy, 264, 1e-12);
    EXPECT_TRUE(f.up_camera->isApprox(d["gravity_up_unit_vector_in_cam"].Vec3(), 1e-6)) << f.name;
    const JsonAt objects = d["objects"];
    ASSERT_EQ(f.boxes.size(), objects.ArraySize()) << f.name;
    for (std::size_t i = 0; i < f.boxes.size(); ++i) {
      const GtBox& g = f.boxes[i];
      EXPECT_LT((g.camera_from_box.translation - objects[i]["centroid_cam_m"].Vec3()).norm(), 1e-6) << f.name << i;
      // Every corner of the derived box is a corner of ours (to 0.1 mm: the
      // file's Rtilt has 5 decimals and is not quite orthonormal; our
      // rotation is).
      const OrientedBox ours{g.camera_from_box.translation, g.camera_from_box.RotationMatrix(), g.size_m};
      for (std::size_t k = 0; k < 8; ++k) {
        const Eigen::Vector3d theirs = objects[i]["corners_cam_m"][k].Vec3();
        double best = 1e9;
        for (const Eigen::Vector3d& c : ours.Corners()) best = std::min(best, (c - theirs).norm());
        EXPECT_LT(best, 1e-4) << f.name << " box " << i << " corner " << k;
      }
      // The centre projects into the image, and near it the depth map holds
      // a point of the box (grown 10 cm for sensor noise).
      const Eigen::Vector2d uv = cam.Project(g.camera_from_box.translation);
      EXPECT_TRUE(cam.InImage(uv)) << f.name << " box " << i;
      const OrientedBox grown{ours.center, ours.axes, ours.extents + Eigen::Vector3d::Constant(0.2)};
      bool hit = false;
      for (int dv = -8; dv <= 8 && !hit; ++dv)
        for (int du = -8; du <= 8 && !hit; ++du) {
          const int u = cvRound(uv.x()) + du, v = cvRound(uv.y()) + dv;
          if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
          const float z = f.frame.depth_m.at<float>(v, u);
          hit = z > 0 && grown.Contains(cam.BackProject({u, v}, z));
        }
      near_depth += hit;
      ++boxes;
    }
  }
  EXPECT_EQ(boxes, 17);
  EXPECT_GE(near_depth, 12) << "boxes whose centre pixel sees the box";  // the rest are occluded from the front
}

TEST(SunrgbdImport, WritesLoadableFramesWithAMaskPerBox) {
  SKIP_WITHOUT_DATA();
  const fs::path out = fs::temp_directory_path() / "sp_real_sunrgbd";
  fs::remove_all(out);
  WriteImportedFrames(ImportSunrgbd(kSrc), out);
  const std::vector<std::pair<std::string, std::size_t>> expected = {
      {"sunrgbd_000001", 6}, {"sunrgbd_000002", 2}, {"sunrgbd_000003", 5}, {"sunrgbd_000004", 4}};
  for (const auto& [name, count] : expected) {
    const Frame f = LoadFrame(out / name);
    EXPECT_EQ(f.rgb.size(), cv::Size(730, 530));
    ASSERT_EQ(f.objects.size(), count) << name;
    // Well above the pipeline's 30-pixel floor (the smallest, a far lamp, has ~200).
    for (const FrameObject& o : f.objects) EXPECT_GT(cv::countNonZero(f.masks.at(o.id)), 100) << name << " " << o.name;
    EXPECT_TRUE(f.mesh_paths.empty());
    const GtScene gt = ReadGroundTruth(out / name / "gt.json");
    ASSERT_EQ(gt.objects.size(), count);
    for (const GtObject& o : gt.objects) EXPECT_NEAR(*o.tilt_deg, 0.0, 0.01) << "annotated boxes are upright";
  }
}

}  // namespace
}  // namespace spatialpin::real

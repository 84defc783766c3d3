#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "spatialpin/models/registry.h"
#include "spatialpin/util/expect_error_test.h"

#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

const std::filesystem::path kData = std::filesystem::path(SPATIALPIN_SOURCE_DIR) / "src/spatialpin/models/testdata";

std::string Spec(const char* file) { return "onnx:" + (kData / file).string(); }

using testing::ErrorOf;

// affine_depth.onnx: depth = 0.2 r + 0.3 g + 0.5 b + 1 on values / 255.
double Affine(double b, double g, double r) { return (0.2 * r + 0.3 * g + 0.5 * b) / 255 + 1; }

TEST(OnnxDepth, AffineModelGivesKnownMetricDepthAtImageSize) {
  const auto est = MakeDepthEstimator(Spec("affine_depth.onnx"));
  // Twice the model's 16x12 input; the halves map exactly onto model columns.
  cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar(50, 100, 200));
  bgr.colRange(16, 32).setTo(cv::Scalar(255, 0, 10));
  const cv::Mat d = est->Estimate(bgr, cv::Mat(), nullptr);
  ASSERT_EQ(d.size(), bgr.size());
  ASSERT_EQ(d.type(), CV_32F);
  EXPECT_NEAR(d.at<float>(5, 3), Affine(50, 100, 200), 1e-5);
  EXPECT_NEAR(d.at<float>(20, 30), Affine(255, 0, 10), 1e-5);
}

TEST(OnnxDepth, CardUnitsApply) {
  const auto dir = std::filesystem::temp_directory_path() / "sp_models_card_units";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "mm.json") << R"({"input_width": 16, "input_height": 12, "channel_order": "bgr",
                                        "output": {"kind": "metric_depth", "units": "mm"}})";
  const auto est = MakeDepthEstimator(Spec("affine_depth.onnx"), {(dir / "mm.json").string(), {}});
  const cv::Mat d = est->Estimate(cv::Mat(12, 16, CV_8UC3, cv::Scalar(255, 0, 0)), cv::Mat(), nullptr);
  EXPECT_NEAR(d.at<float>(0, 0), (0.2 * 1 + 1) * 0.001, 1e-7);  // bgr order: blue lands on weight 0.2
}

TEST(OnnxDepth, WrongOutputShapeNamesModelAndShape) {
  const auto est = MakeDepthEstimator(Spec("two_channel_depth.onnx"));
  const std::string e = ErrorOf([&] { est->Estimate(cv::Mat(12, 16, CV_8UC3, cv::Scalar::all(9)), cv::Mat(), nullptr); });
  EXPECT_NE(e.find("two_channel_depth.onnx"), std::string::npos) << e;
  EXPECT_NE(e.find("1x2x12x16"), std::string::npos) << e;
}

TEST(OnnxDepth, MissingOrCorruptModelIsAClearError) {
  const auto dir = std::filesystem::temp_directory_path() / "sp_models_corrupt";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.onnx") << "this is not protobuf";
  std::filesystem::copy_file(kData / "affine_depth.json", dir / "bad.json",
                             std::filesystem::copy_options::overwrite_existing);
  std::string e = ErrorOf([&] { MakeDepthEstimator("onnx:" + (dir / "bad.onnx").string()); });
  EXPECT_NE(e.find("bad.onnx"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot load"), std::string::npos) << e;
  e = ErrorOf([&] { MakeDepthEstimator("onnx:" + (dir / "absent.onnx").string()); });
  EXPECT_NE(e.find("no model card"), std::string::npos) << e;
  e = ErrorOf([&] { MakeDepthEstimator("onnx:" + (dir / "absent.onnx").string(), {(kData / "affine_depth.json").string(), {}}); });
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;
}

TEST(OnnxDepth, FovCardIsRejectedForDepth) {
  const std::string e = ErrorOf([&] { MakeDepthEstimator(Spec("affine_fov.onnx")); });
  EXPECT_NE(e.find("fov_v"), std::string::npos) << e;
}

TEST(SensorDepth, PassesSensorDepthResizedAndSanitised) {
  const auto est = MakeDepthEstimator("sensor");
  cv::Mat sensor(2, 2, CV_32F, cv::Scalar(1.5f));
  sensor.at<float>(0, 1) = -2.f;
  const cv::Mat d = est->Estimate(cv::Mat(4, 4, CV_8UC3), sensor, nullptr);
  ASSERT_EQ(d.size(), cv::Size(4, 4));
  EXPECT_EQ(d.at<float>(3, 0), 1.5f);
  EXPECT_EQ(d.at<float>(0, 3), 0.f);
  EXPECT_NE(ErrorOf([&] { est->Estimate(cv::Mat(4, 4, CV_8UC3), cv::Mat(), nullptr); }).find("sensor depth"),
            std::string::npos);
}

TEST(OnnxFov, ModelFovGivesFocalLength) {
  const auto est = MakeIntrinsicsEstimator(Spec("affine_fov.onnx"));
  IntrinsicsInput in;
  in.bgr = cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 255));  // red = 1: fov = 40 + 20 = 60 deg
  const PinholeCamera cam = est->Estimate(in);
  EXPECT_EQ(cam.width, 64);
  EXPECT_NEAR(cam.fy, 48 / (2 * std::tan(M_PI / 6)), 1e-3);
  EXPECT_NEAR(cam.fx, cam.fy, 1e-9);
}

TEST(GivenIntrinsics, FixedFovAndGivenCamera) {
  IntrinsicsInput in;
  in.bgr = cv::Mat(30, 40, CV_8UC3);
  EXPECT_NEAR(MakeIntrinsicsEstimator("fov:90")->Estimate(in).fy, 15, 1e-9);
  const auto given = MakeIntrinsicsEstimator("given");
  EXPECT_NE(ErrorOf([&] { given->Estimate(in); }).find("camera.json"), std::string::npos);
  in.given = PinholeCamera::FromVerticalFov(1.0, 40, 30);
  EXPECT_DOUBLE_EQ(given->Estimate(in).fy, in.given->fy);
  in.given = PinholeCamera::FromVerticalFov(1.0, 80, 60);
  EXPECT_NE(ErrorOf([&] { given->Estimate(in); }).find("80x60"), std::string::npos);
}

}  // namespace
}  // namespace spatialpin

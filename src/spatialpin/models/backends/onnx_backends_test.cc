#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "spatialpin/models/registry.h"
#include "spatialpin/util/expect_error_test.h"

#include "spatialpin/models/backends/model_runner.h"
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

// OpenCV 4.6 fuses the scale into a MatMul of two variable inputs and drops
// it (SAM's attn / sqrt(c)); with fusion off the graph computes what it says.
TEST(OnnxRunner, ScaleAfterMatMulOfTwoInputsIsNotDropped) {
  const ModelCard card = ModelCard::Load(kData / "attention_scale.json");
  OnnxRunner runner((kData / "attention_scale.onnx").string(), card);
  cv::Mat bgr(12, 16, CV_8UC3);
  cv::randu(bgr, 0, 255);
  const cv::Mat raw = runner.Run(bgr);
  ASSERT_EQ(raw.total(), 9u);
  const cv::Mat blob = card.MakeInputBlob(bgr);
  const cv::Mat x(3, 12 * 16, CV_32F, const_cast<float*>(blob.ptr<float>()));
  const cv::Mat gram = x * x.t() / 4;
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(raw.ptr<float>()[i], gram.ptr<float>()[i], 1e-4 * std::abs(gram.ptr<float>()[i]));
}

TEST(OnnxRunner, LoadFailureNamesNodeAndOpAndTheTorchScriptBackend) {
  const std::string e = ErrorOf([] { MakeDepthEstimator(Spec("unsupported_op.onnx")); });
  EXPECT_NE(e.find("unsupported_op.onnx"), std::string::npos) << e;
  EXPECT_NE(e.find("Trilu"), std::string::npos) << e;
  EXPECT_NE(e.find("causal_mask"), std::string::npos) << e;
  EXPECT_NE(e.find("the torchscript: backend runs such models"), std::string::npos) << e;
}

TEST(OnnxRunner, RunFailureNamesTheFailingNodeNotTheInputSize) {
  // The graph reshapes to 3x192 (its 16x12 input); a card feeding 32x24 breaks that Reshape.
  ModelCard card = ModelCard::Load(kData / "attention_scale.json");
  card.input_width = 32, card.input_height = 24;
  OnnxRunner runner((kData / "attention_scale.onnx").string(), card);
  const std::string e = ErrorOf([&] { runner.Run(cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(3))); });
  EXPECT_NE(e.find("OpenCV DNN failed at node"), std::string::npos) << e;
  EXPECT_NE(e.find("(op Reshape)"), std::string::npos) << e;
  EXPECT_NE(e.find("1x3x24x32 input"), std::string::npos) << e;
  EXPECT_NE(e.find("torchscript:"), std::string::npos) << e;
}

TEST(OnnxRunner, IntegerInputsAreRefusedNamingTheTorchScriptBackend) {
  const ModelCard card = ModelCard::Load(kData / "attention_scale.json");
  OnnxRunner runner((kData / "attention_scale.onnx").string(), card);
  const std::string e = ErrorOf([&] {
    runner.Run(cv::Mat(12, 16, CV_8UC3, cv::Scalar::all(3)), {{"input_ids", cv::Mat(1, 4, CV_32S), BlobType::kInt64}});
  });
  EXPECT_NE(e.find("input \"input_ids\" is int64"), std::string::npos) << e;
  EXPECT_NE(e.find("torchscript:"), std::string::npos) << e;
}

}  // namespace
}  // namespace spatialpin

// The TorchScript backends against torch itself: the models in
// testdata/torchscript are architecture-faithful exports (random weights,
// reduced size) written by scripts/make_torch_models.py with torch's outputs
// on fixed inputs beside them.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/models/registry.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/models/backends/torch_runner.h"
#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/inpainter.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(SPATIALPIN_SOURCE_DIR) / "src/spatialpin/models/testdata/torchscript";

using testing::ErrorOf;

// torch's output: NAME.bin (float32) and NAME.shape.json.
cv::Mat Reference(const std::string& name) {
  const auto shape = nlohmann::json::parse(ReadFileBytes(kDir / (name + ".shape.json"))).get<std::vector<int>>();
  const std::string bytes = ReadFileBytes(kDir / (name + ".bin"));
  std::vector<int> dims = shape;
  if (dims.size() < 2) dims.insert(dims.begin(), 1);
  cv::Mat m(int(dims.size()), dims.data(), CV_32F);
  EXPECT_EQ(bytes.size(), m.total() * sizeof(float)) << name;
  std::memcpy(m.data, bytes.data(), std::min(bytes.size(), m.total() * sizeof(float)));
  return m;
}

double MaxAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  EXPECT_EQ(a.total(), b.total());
  double d = 0;
  for (size_t i = 0; i < std::min(a.total(), b.total()); ++i)
    d = std::max(d, double(std::abs(a.ptr<float>()[i] - b.ptr<float>()[i])));
  return d;
}

double MaxAbs(const cv::Mat& a) {
  double lo, hi;
  cv::minMaxIdx(a.reshape(1, 1), &lo, &hi);
  return std::max(std::abs(lo), std::abs(hi));
}

cv::Mat Image(const char* file) { return cv::imread((kDir / file).string(), cv::IMREAD_COLOR); }

std::unique_ptr<ModelRunner> Runner(const char* card) {
  return MakeModelRunner("torchscript:" + (kDir / card).string(), "test", "", {});
}

TEST(TorchDepth, DepthAnythingV2MatchesTorch) {
  const cv::Mat bgr = Image("depth_input.png");
  const cv::Mat ref = Reference("depth_anything_v2_tiny.out");  // 1x98x98 metres (sigmoid * 10)
  const cv::Mat raw = Runner("depth_anything_v2_tiny.json")->Run(bgr);
  EXPECT_LT(MaxAbsDiff(raw, ref), 1e-4 * MaxAbs(ref));

  const auto est = MakeDepthEstimator("torchscript:" + (kDir / "depth_anything_v2_tiny.json").string());
  const cv::Mat d = est->Estimate(bgr, cv::Mat(), nullptr);
  ASSERT_EQ(d.size(), bgr.size());
  EXPECT_LT(MaxAbsDiff(d, ref), 1e-4 * MaxAbs(ref));
  EXPECT_NE(est->Name().find("depth_anything_v2_tiny.pt"), std::string::npos);
}

TEST(TorchDepth, KeepAspectFeedsMultiplesOf14AndMapsBackToTheImage) {
  // A 3:2 image: the short side reaches 98, the long one 147 (a multiple of
  // 14): the ViT's interpolated position embedding takes any such grid.
  cv::Mat bgr;
  cv::resize(Image("depth_input.png"), bgr, cv::Size(150, 100));
  const auto runner = Runner("depth_anything_v2_tiny.json");
  const cv::Mat raw = runner->Run(bgr);
  ASSERT_EQ(raw.dims, 3);
  EXPECT_EQ(raw.size[1], 98);
  EXPECT_EQ(raw.size[2], 154);  // round(150 * 0.98) = 147 -> rounded up to 154
  const auto est = MakeDepthEstimator("torchscript:" + (kDir / "depth_anything_v2_tiny.json").string());
  const cv::Mat d = est->Estimate(bgr, cv::Mat(), nullptr);
  EXPECT_EQ(d.size(), bgr.size());
  EXPECT_GT(cv::countNonZero(d > 0), int(d.total()) * 9 / 10);
}

TEST(TorchFov, ResNetRegressorMatchesTorch) {
  const cv::Mat bgr = Image("fov_input.png");
  const double fov_deg = Reference("resnet_fov_tiny.out").ptr<float>()[0];
  const auto est = MakeIntrinsicsEstimator("torchscript:" + (kDir / "resnet_fov_tiny.json").string());
  const PinholeCamera cam = est->Estimate({bgr, {}, {}});
  const double fy = (bgr.rows / 2.0) / std::tan(fov_deg * M_PI / 180 / 2);
  EXPECT_NEAR(cam.fy, fy, 1e-4 * fy);
}

TEST(TorchSam, EncoderOnceThenDecoderPerBoxMatchesTorch) {
  const cv::Mat bgr = Image("sam_input.png");  // 128x96: long side fills the 128 input, 32 rows of padding
  const auto encoder = Runner("sam_tiny.json");
  const std::vector<NamedBlob> enc = encoder->RunAll(bgr);
  ASSERT_EQ(enc.size(), 1u);
  EXPECT_EQ(enc[0].name, "image_embeddings");
  const cv::Mat emb_ref = Reference("sam_tiny.embeddings");
  EXPECT_LT(MaxAbsDiff(enc[0].blob, emb_ref), 1e-4 * MaxAbs(emb_ref));

  const auto decoder = MakeDecoderRunner(encoder->card());
  ASSERT_TRUE(decoder);
  const ModelCard& card = encoder->card();
  const cv::Rect box(30, 20, 60, 50);  // the script's prompt, in image (= input) pixels
  const int label_dims[] = {1, 2};
  cv::Mat labels(2, label_dims, CV_32F);
  labels.at<float>(0, 0) = 2, labels.at<float>(0, 1) = 3;
  const std::vector<NamedBlob> dec =
      decoder->RunAll(cv::Mat(), {enc[0], {"point_coords", card.BoxToModel(box, bgr.size())}, {"point_labels", labels}});
  cv::Mat masks_ref = Reference("sam_tiny.masks"), iou_ref = Reference("sam_tiny.iou");
  EXPECT_LT(MaxAbsDiff(BlobNamed(dec, "masks", "test"), masks_ref), 1e-4 * MaxAbs(masks_ref));
  EXPECT_LT(MaxAbsDiff(BlobNamed(dec, "iou_predictions", "test"), iou_ref), 1e-4 * MaxAbs(iou_ref));

  // The segmenter picks the best-IoU mask, crops the padding away, resizes.
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (iou_ref.ptr<float>()[i] > iou_ref.ptr<float>()[best]) best = i;
  const cv::Mat best_map(32, 32, CV_32F, masks_ref.ptr<float>() + best * 32 * 32);
  const cv::Mat expected = card.ToMask(best_map, bgr.size());
  const auto seg = MakeSegmenter("torchscript:" + (kDir / "sam_tiny.json").string());
  SegmentPrompt prompt;
  prompt.box = box;
  const cv::Mat mask = seg->Segment(bgr, prompt);
  ASSERT_EQ(mask.size(), bgr.size());
  EXPECT_LE(cv::countNonZero(mask != expected), int(mask.total()) / 200);  // threshold ties at float noise only
  // A second box on the same image reuses the encoding (and gives a mask).
  prompt.box = cv::Rect(5, 5, 40, 30);
  EXPECT_EQ(seg->Segment(bgr, prompt).size(), bgr.size());
}

TEST(TorchLama, FfcInpainterMatchesTorchInsideTheHole) {
  const cv::Mat bgr = Image("lama_input.png");
  cv::Mat mask = cv::imread((kDir / "lama_mask.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat ref = Reference("lama_tiny.out");  // 1x3x48x64 RGB in [0, 1]
  const auto inp = MakeInpainter("torchscript:" + (kDir / "lama_tiny.json").string());
  const cv::Mat out = inp->Inpaint(bgr, mask);
  int worst = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        const int got = out.at<cv::Vec3b>(y, x)[2 - c];
        const int want = mask.at<uchar>(y, x) ? int(std::lround(255 * ref.ptr<float>()[(c * 48 + y) * 64 + x]))
                                              : bgr.at<cv::Vec3b>(y, x)[2 - c];
        worst = std::max(worst, std::abs(got - want));
      }
  EXPECT_LE(worst, 1);
}

TEST(TorchLama, RunsOnACropAroundTheHoleInMultiplesOf8) {
  // A small hole in a large image: the card's crop_margin 1 feeds the hole's
  // box grown by its size (about 3x3 boxes), padded to multiples of 8.
  cv::Mat bgr(300, 400, CV_8UC3, cv::Scalar(40, 90, 160)), mask(300, 400, CV_8U, cv::Scalar(0));
  cv::randu(bgr, 0, 255);
  mask(cv::Rect(200, 100, 21, 13)).setTo(255);
  const auto runner = Runner("lama_tiny.json");
  const cv::Mat crop = bgr(cv::Rect(179, 79, 63, 39));
  const cv::Mat raw = runner->Run(crop, {{"mask", runner->card().MakeMaskBlob(cv::Mat(crop.size(), CV_8U, cv::Scalar(0)))}});
  EXPECT_EQ(raw.size[2], 40);
  EXPECT_EQ(raw.size[3], 64);
  const auto inp = MakeInpainter("torchscript:" + (kDir / "lama_tiny.json").string());
  const cv::Mat out = inp->Inpaint(bgr, mask);
  int changed_outside = 0, changed_inside = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const bool changed = out.at<cv::Vec3b>(y, x) != bgr.at<cv::Vec3b>(y, x);
      (mask.at<uchar>(y, x) ? changed_inside : changed_outside) += changed;
    }
  EXPECT_EQ(changed_outside, 0);
  EXPECT_GT(changed_inside, 21 * 13 / 2);
}

TEST(TorchLoad, NewerPyTorchFilesFailSayingSoAndHowToReexport) {
  const auto load = [](const char* file) {
    return ErrorOf([&] { TorchRunner((kDir / file).string(), ModelCard::Load(kDir / "resnet_fov_tiny.json")); });
  };
  const std::string version = load("newer_format.pt");
  EXPECT_NE(version.find("newer_format.pt"), std::string::npos) << version;
  EXPECT_NE(version.find("saved by a newer PyTorch (archive format 11; LibTorch 1.13 reads up to 10)"),
            std::string::npos)
      << version;
  EXPECT_NE(version.find("re-export it with PyTorch 1.13"), std::string::npos) << version;
  const std::string op = load("newer_op.pt");
  EXPECT_NE(op.find("aten::scaled_dot_product_attention, which LibTorch 1.13 does not have"), std::string::npos) << op;
  EXPECT_NE(op.find("re-export it with PyTorch 1.13"), std::string::npos) << op;
  const std::string pickle = load("state_dict.pt");
  EXPECT_NE(pickle.find("not a TorchScript archive"), std::string::npos) << pickle;
  EXPECT_NE(load("no_such.pt").find("no such file"), std::string::npos);
}

TEST(TorchLoad, MissingPositionalInputNamesWhatIsFed) {
  ModelCard card = ModelCard::Load(kDir / "lama_tiny.json");
  TorchRunner runner(card.model_path, card);
  const std::string e = ErrorOf([&] { runner.Run(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(9))); });
  EXPECT_NE(e.find("the card's input \"mask\" is not fed (the backend feeds: image)"), std::string::npos) << e;
}

TEST(TorchLoad, ThreadCountIsSettable) {
  const int before = TorchThreads();
  ModelCard card = ModelCard::Load(kDir / "resnet_fov_tiny.json");
  TorchRunner runner(card.model_path, card, 1);
  EXPECT_EQ(TorchThreads(), 1);
  TorchRunner restore(card.model_path, card, before);
  EXPECT_EQ(TorchThreads(), before);
}

}  // namespace
}  // namespace spatialpin

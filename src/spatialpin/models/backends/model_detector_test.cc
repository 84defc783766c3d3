// The in-process OWL-ViT-style detector against torch: owlvit_tiny (Hugging
// Face's OwlViTForObjectDetection architecture reduced, random weights) with
// torch's logits and boxes for three queries on its test image beside it.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/models/registry.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/models/box_detector.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(SPATIALPIN_SOURCE_DIR) / "src/spatialpin/models/testdata/torchscript";

TEST(ModelDetector, OwlVitScoresAndBoxesMatchTorchPerQuery) {
  const auto expected = nlohmann::json::parse(ReadFileBytes(kDir / "owlvit_tiny_expected.json"));
  const cv::Mat bgr = cv::imread((kDir / "owlvit_tiny_image.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(bgr.size(), cv::Size(128, 128));
  const auto det = MakeBoxDetector("torchscript:" + (kDir / "owlvit_tiny.json").string());
  const int patches = expected["patches"], queries = int(expected["queries"].size());
  const auto& logits = expected["logits"]["values"];
  const auto& boxes = expected["pred_boxes"]["values"];
  for (int q = 0; q < queries; ++q) {
    const std::vector<Detection> found = det->Detect(bgr, expected["queries"][q]);
    ASSERT_EQ(int(found.size()), patches) << "min_score 0 keeps every patch";
    // Best first; the best is torch's best patch, with its sigmoid score and box.
    const int best = expected["best_patch_per_query"][q];
    const double logit = logits[best * queries + q];
    EXPECT_NEAR(found[0].score, 1 / (1 + std::exp(-logit)), 1e-4) << q;
    const double cx = boxes[best * 4 + 0], cy = boxes[best * 4 + 1], w = boxes[best * 4 + 2], h = boxes[best * 4 + 3];
    const cv::Rect want(cv::Point(int(std::lround((cx - w / 2) * 128)), int(std::lround((cy - h / 2) * 128))),
                        cv::Point(int(std::lround((cx + w / 2) * 128)), int(std::lround((cy + h / 2) * 128))));
    EXPECT_EQ(found[0].box, want & cv::Rect(0, 0, 128, 128)) << q;
    for (size_t i = 1; i < found.size(); ++i) EXPECT_LE(found[i].score, found[i - 1].score);
  }
}

TEST(ModelDetector, BoxesScaleBackToTheImageAndCardsNeedATokenizer) {
  const auto det = MakeBoxDetector("torchscript:" + (kDir / "owlvit_tiny.json").string());
  cv::Mat big;
  cv::resize(cv::imread((kDir / "owlvit_tiny_image.png").string()), big, cv::Size(256, 192), 0, 0, cv::INTER_NEAREST);
  for (const Detection& d : det->Detect(big, "a photo of a red square"))
    EXPECT_TRUE((d.box & cv::Rect(0, 0, 256, 192)) == d.box);

  const auto dir = std::filesystem::temp_directory_path() / "sp_model_detector";
  std::filesystem::create_directories(dir);
  auto card = nlohmann::json::parse(ReadFileBytes(kDir / "owlvit_tiny.json"));
  card.erase("tokenizer");
  card["model"] = (kDir / "owlvit_tiny.pt").string();
  std::ofstream(dir / "no_tokenizer.json") << card.dump();
  const std::string e = testing::ErrorOf([&] { MakeBoxDetector("torchscript:" + (dir / "no_tokenizer.json").string()); });
  EXPECT_NE(e.find("names no \"tokenizer\""), std::string::npos) << e;
}

}  // namespace
}  // namespace spatialpin

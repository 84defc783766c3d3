#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "spatialpin/models/registry.h"
#include "spatialpin/bench/stages.h"
#include "spatialpin/models/backends/model_runner.h"
#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/inpainter.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/util/error.h"

namespace spatialpin::bench {
namespace {

// The full-size shapes are generated on demand, not committed:
//   /usr/bin/python3 scripts/make_torch_models.py --full DIR
constexpr int kThreads = 2;  // the whole 2-core machine, as a user would run them

std::string Card(const std::filesystem::path& dir, const char* name) {
  const auto path = dir / name;
  if (!std::filesystem::exists(path))
    throw Error(fmt::format("bench: {} is missing; run /usr/bin/python3 scripts/make_torch_models.py --full {}",
                            path.string(), dir.string()));
  return "torchscript:" + path.string();
}

ModelOptions Threads() {
  ModelOptions o;
  o.threads = kThreads;
  return o;
}

// A seeded 640x480 photo-like image (noise over gradients).
cv::Mat TestImage(int w, int h) {
  cv::Mat bgr(h, w, CV_8UC3);
  cv::RNG rng(7);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(x * 255 / w + rng.uniform(-20, 20)),
                                          cv::saturate_cast<uchar>(y * 255 / h + rng.uniform(-20, 20)),
                                          cv::saturate_cast<uchar>(128 + rng.uniform(-40, 40)));
  return bgr;
}

}  // namespace

void RegisterModelBenchStages(BenchRegistry& registry) {
  const char* env = std::getenv("SPATIALPIN_BENCH_MODELS");
  if (!env || !*env) return;
  const std::filesystem::path dir(env);
  registry.Register(
      "models.depth_anything_v2_small_518",
      "Depth Anything V2 small shape (ViT-S/14 + DPT, random weights) on a 518x518 image, TorchScript, 2 threads",
      [dir] {
        auto est = std::shared_ptr<DepthEstimator>(MakeDepthEstimator(Card(dir, "depth_anything_v2_small.json"), Threads()));
        auto bgr = std::make_shared<cv::Mat>(TestImage(518, 518));
        return [est, bgr] { est->Estimate(*bgr, cv::Mat(), nullptr); };
      });
  registry.Register(
      "models.sam_vit_b_encoder_1024",
      "SAM ViT-B image encoder shape on a 640x480 image (long side to 1024, padded), TorchScript, 2 threads",
      [dir] {
        auto runner = std::shared_ptr<ModelRunner>(
            MakeModelRunner(Card(dir, "sam_vit_b.json"), "bench", "", {}, {}, kThreads));
        auto bgr = std::make_shared<cv::Mat>(TestImage(640, 480));
        return [runner, bgr] { runner->RunAll(*bgr); };
      });
  registry.Register(
      "models.sam_vit_b_decoder_per_box",
      "SAM ViT-B prompt encoder + mask decoder for one box on an already encoded 640x480 image, to a full-size mask",
      [dir] {
        auto seg = std::shared_ptr<Segmenter>(MakeSegmenter(Card(dir, "sam_vit_b.json"), Threads()));
        auto bgr = std::make_shared<cv::Mat>(TestImage(640, 480));
        auto prompt = std::make_shared<SegmentPrompt>();
        prompt->box = cv::Rect(200, 150, 180, 140);
        seg->Segment(*bgr, *prompt);  // the encoding, once
        return [seg, bgr, prompt] { seg->Segment(*bgr, *prompt); };
      });
  registry.Register(
      "models.big_lama_512_crop",
      "big-lama shape (FFC ResNet, 18 blocks, torch.fft) on the ~512x512 crop around a 170x170 hole in 640x480",
      [dir] {
        auto inp = std::shared_ptr<Inpainter>(MakeInpainter(Card(dir, "big_lama.json"), Threads()));
        auto bgr = std::make_shared<cv::Mat>(TestImage(640, 480));
        auto mask = std::make_shared<cv::Mat>(480, 640, CV_8U, cv::Scalar(0));
        (*mask)(cv::Rect(235, 155, 170, 170)).setTo(255);
        return [inp, bgr, mask] { inp->Inpaint(*bgr, *mask); };
      });
}

}  // namespace spatialpin::bench

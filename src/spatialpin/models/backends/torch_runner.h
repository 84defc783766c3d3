#pragma once

#include <memory>
#include <string>
#include <vector>

#include "spatialpin/models/backends/model_runner.h"

namespace spatialpin {

// In-process TorchScript through LibTorch (the one translation unit that
// includes torch headers, for build time). The model's forward takes its
// inputs positionally in the card's "inputs" order (default: the image, then
// the extra blobs as given) and returns a tensor, a tuple of tensors (named
// by the card's "outputs") or a dict of them.
class TorchRunner : public ModelRunner {
 public:
  // Throws naming the model when the file is missing, not a TorchScript
  // archive, or saved by a newer PyTorch than LibTorch 1.13 reads (saying
  // how to re-export). `threads` > 0 sets LibTorch's intra-op threads.
  TorchRunner(const std::string& path, ModelCard card, int threads = 0);
  ~TorchRunner() override;
  std::string Name() const override { return "torchscript model " + path_; }
  cv::Mat Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const override;
  std::vector<NamedBlob> RunAll(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const override;

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

// LibTorch's intra-op thread count (for messages and the bench).
int TorchThreads();

}  // namespace spatialpin

#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "spatialpin/models/backends/kserve_client.h"
#include "spatialpin/models/model_card.h"

namespace spatialpin {

// What a blob holds for the model: CV_32F values fed as float32, CV_32S as
// int64 (token ids), CV_8U or CV_32F 0/1 as bool.
enum class BlobType { kFloat32, kInt64, kBool };

// A named tensor beside the image: an N-dimensional blob (a segmenter's 1x4
// box, an inpainter's 1x1xHxW mask, a detector's token ids), or an output.
struct NamedBlob {
  std::string name;
  cv::Mat blob;
  BlobType type = BlobType::kFloat32;
};

// The blob named `name` among `blobs` (the first when `name` is empty);
// throws naming `what` and the names there are.
const cv::Mat& BlobNamed(const std::vector<NamedBlob>& blobs, const std::string& name, const std::string& what);

// Feeds an image (and any further inputs) to a model as its card says and
// returns the raw output tensor (N-dimensional CV_32F); shared by the depth,
// FOV, segmenter and inpainter backends.
class ModelRunner {
 public:
  virtual ~ModelRunner() = default;
  virtual std::string Name() const = 0;
  virtual cv::Mat Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const = 0;
  // Every output, named (by the card's "outputs" for a tuple). Runners with
  // one output return Run's. An empty `bgr` feeds no image (a decoder).
  virtual std::vector<NamedBlob> RunAll(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const;
  const ModelCard& card() const { return card_; }

 protected:
  explicit ModelRunner(ModelCard card) : card_(std::move(card)) {}
  ModelCard card_;
};

// In-process ONNX with OpenCV DNN.
class OnnxRunner : public ModelRunner {
 public:
  // Throws naming the model when the file is missing, corrupt, or uses ops
  // OpenCV cannot run (naming the node and op). Layer fusion is off: it
  // silently changes some graphs' results.
  OnnxRunner(const std::string& path, ModelCard card);
  std::string Name() const override { return "onnx model " + path_; }
  // A failure names the first layer that fails (node and op).
  cv::Mat Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const override;

 private:
  std::string FailingLayer(const std::vector<NamedBlob>& fed) const;
  std::string path_;
  mutable std::mutex mutex_;  // cv::dnn::Net::forward is not const
  mutable cv::dnn::Net net_;
};

// A remote model over the KServe v2 REST protocol.
class KServeRunner : public ModelRunner {
 public:
  KServeRunner(KServeClient client, ModelCard card, std::string input_name);
  std::string Name() const override { return client_.Describe(); }
  cv::Mat Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const override;

 private:
  KServeClient client_;
  std::string input_name_;
};

// The output's last `keep` dimensions after dropping leading unit ones
// (1x1xHxW -> HxW for keep = 2). Throws naming `what` and the shape, and
// saying it is not `expected`, when more dimensions remain or fewer exist.
std::vector<int> TrailingDims(const cv::Mat& raw, int keep, const std::string& what, const std::string& expected);

// A KServe model's card: the file at `card_path`, or else its first input's
// metadata shape (1x3xHxW) with `default_output` as the output section.
ModelCard KServeCard(const KServeClient& client, const KServeModelInfo& info, const std::string& card_path,
                     const nlohmann::json& default_output);

// Card and runner for a parsed spec ("onnx", "torchscript" or "kserve"). `card_path` empty
// means the card beside an ONNX model, or for KServe the server's metadata
// input shape with `default_output` ({"kind": ...}) as the output section.
// "onnx:CARD.json" names the card, whose "model" names the ONNX file (the
// same for torchscript:). `threads` > 0 sets LibTorch's thread count.
std::unique_ptr<ModelRunner> MakeModelRunner(const std::string& spec, const std::string& what,
                                             const std::string& card_path, const nlohmann::json& default_output,
                                             const KServeOptions& options = {}, int threads = 0);
// The runner for a card's "decoder" (SAM): its file's extension picks
// TorchScript (.pt) or ONNX, its card is `card` with the decoder's inputs
// and outputs. Null when the card has no decoder.
std::unique_ptr<ModelRunner> MakeDecoderRunner(const ModelCard& card, int threads = 0);

}  // namespace spatialpin

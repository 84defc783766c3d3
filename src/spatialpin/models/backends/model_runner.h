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

// A further named input beside the image: an N-dimensional CV_32F blob
// (a segmenter's 1x4 box, an inpainter's 1x1xHxW mask).
struct NamedBlob {
  std::string name;
  cv::Mat blob;
};

// Feeds an image (and any further inputs) to a model as its card says and
// returns the raw output tensor (N-dimensional CV_32F); shared by the depth,
// FOV, segmenter and inpainter backends.
class ModelRunner {
 public:
  virtual ~ModelRunner() = default;
  virtual std::string Name() const = 0;
  virtual cv::Mat Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const = 0;
  const ModelCard& card() const { return card_; }

 protected:
  explicit ModelRunner(ModelCard card) : card_(std::move(card)) {}
  ModelCard card_;
};

// In-process ONNX with OpenCV DNN.
class OnnxRunner : public ModelRunner {
 public:
  // Throws naming the model when the file is missing, corrupt, or uses ops
  // OpenCV cannot run.
  OnnxRunner(const std::string& path, ModelCard card);
  std::string Name() const override { return "onnx model " + path_; }
  cv::Mat Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra = {}) const override;

 private:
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

// Card and runner for a parsed spec ("onnx" or "kserve"). `card_path` empty
// means the card beside an ONNX model, or for KServe the server's metadata
// input shape with `default_output` ({"kind": ...}) as the output section.
// "onnx:CARD.json" names the card, whose "model" names the ONNX file.
std::unique_ptr<ModelRunner> MakeModelRunner(const std::string& spec, const std::string& what,
                                             const std::string& card_path, const nlohmann::json& default_output,
                                             const KServeOptions& options = {});

}  // namespace spatialpin

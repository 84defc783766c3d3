#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "spatialpin/models/kserve_client.h"
#include "spatialpin/models/model_card.h"

namespace spatialpin {

// Feeds an image to a model as its card says and returns the raw output
// tensor (N-dimensional CV_32F); shared by the depth and FOV backends.
class ModelRunner {
 public:
  virtual ~ModelRunner() = default;
  virtual std::string Name() const = 0;
  virtual cv::Mat Run(const cv::Mat& bgr) const = 0;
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
  cv::Mat Run(const cv::Mat& bgr) const override;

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
  cv::Mat Run(const cv::Mat& bgr) const override;

 private:
  KServeClient client_;
  std::string input_name_;
};

// Card and runner for a parsed spec ("onnx" or "kserve"). `card_path` empty
// means the card beside an ONNX model, or for KServe the server's metadata
// input shape with `default_output` ({"kind": ...}) as the output section.
std::unique_ptr<ModelRunner> MakeModelRunner(const std::string& spec, const std::string& what,
                                             const std::string& card_path, const nlohmann::json& default_output,
                                             const KServeOptions& options = {});

}  // namespace spatialpin

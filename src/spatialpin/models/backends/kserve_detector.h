#pragma once

#include "spatialpin/models/box_detector.h"
#include "spatialpin/models/backends/kserve_client.h"
#include "spatialpin/models/model_card.h"

namespace spatialpin {

// A text-prompted detector on a KServe v2 server. One infer call per prompt:
//   inputs:  <input_name> FP32 [1, 3, H, W] (the card's preprocessing),
//            <text_input_name> BYTES [1] (the description, UTF-8)
//   outputs: <boxes_name> FP32 [N, 4] or [1, N, 4] (card box_format and
//            box_normalized, over the H x W model input),
//            <scores_name> FP32 [N] or [1, N]
class KServeDetector : public BoxDetector {
 public:
  // Queries the server's metadata (fails here when it is down); throws
  // naming the model when the card's output kind is not "boxes".
  KServeDetector(const std::string& url, const std::string& model, const ModelOptions& options);
  std::string Name() const override { return client_.Describe(); }
  std::vector<Detection> Detect(const cv::Mat& bgr, const std::string& text) const override;

 private:
  KServeClient client_;
  std::string infer_url_;
  KServeOptions options_;
  ModelCard card_;
  std::string input_name_;
};

}  // namespace spatialpin

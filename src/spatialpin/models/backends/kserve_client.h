#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spatialpin/models/backends/http_transport.h"

namespace spatialpin {

// A tensor as the KServe v2 JSON protocol carries it (FP32, row-major data).
struct KServeTensor {
  std::string name;
  std::vector<int64_t> shape;
  std::vector<float> data;
};



// The model's first input and output, from GET /v2/models/{name}.
struct KServeModelInfo {
  std::string input_name, output_name;
  std::vector<int64_t> input_shape;  // -1 for a dynamic dimension
};

// Client for the KServe v2 REST inference protocol (Triton, KServe,
// OpenVINO Model Server, MLServer). Connection errors, timeouts, 429 and
// 5xx are retried with exponential backoff and jitter, honouring
// Retry-After; other failures throw at once. Every error is a
// spatialpin::Error naming the model, the server (without credentials), the
// request and the problem.
class KServeClient {
 public:
  KServeClient(std::string base_url, std::string model, KServeOptions options = {});

  // GET /v2/health/ready then /v2/models/{name}/ready; throws unless both 200.
  void CheckReady() const;
  KServeModelInfo Metadata() const;
  // POST /v2/models/{name}/infer; returns the outputs in the server's order.
  std::vector<KServeTensor> Infer(const std::vector<KServeTensor>& inputs) const;

  // "kserve model NAME at URL", for messages.
  std::string Describe() const;

 private:
  // One request with retries; returns a 2xx response or throws.
  HttpResponse Request(const std::string& method, const std::string& path, const std::string& body) const;

  std::string base_url_, model_;
  KServeOptions options_;
};

}  // namespace spatialpin

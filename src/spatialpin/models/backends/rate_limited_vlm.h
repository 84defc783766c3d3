#pragma once

#include "spatialpin/util/token_bucket.h"
#include "spatialpin/models/vlm.h"

namespace spatialpin {

// A Vlm that takes a token from a shared bucket before each request, so
// every thread of a batch together stays under the service's rate limit.
// Holds references: `inner` and `bucket` must outlive it.
class RateLimitedVlm : public Vlm {
 public:
  RateLimitedVlm(const Vlm& inner, TokenBucket& bucket) : inner_(inner), bucket_(bucket) {}
  std::string Name() const override { return inner_.Name(); }
  std::string Model() const override { return inner_.Model(); }
  VlmReply Complete(const VlmRequest& request) const override {
    bucket_.Acquire();
    return inner_.Complete(request);
  }

 private:
  const Vlm& inner_;
  TokenBucket& bucket_;
};

}  // namespace spatialpin

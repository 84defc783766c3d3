#include "spatialpin/models/backends/rate_limited_vlm.h"

#include <atomic>

#include <gtest/gtest.h>

#include "spatialpin/util/fake_time_test.h"

namespace spatialpin {
namespace {

using testing::FakeTime;

class CountingVlm : public Vlm {
 public:
  std::string Name() const override { return "counting"; }
  std::string Model() const override { return "m1"; }
  VlmReply Complete(const VlmRequest& request) const override {
    ++calls;
    VlmReply reply;
    reply.text = "reply to " + request.stage;
    return reply;
  }
  mutable std::atomic<int> calls{0};
};

TEST(RateLimitedVlm, TakesATokenPerRequestAndForwardsTheReply) {
  FakeTime t;
  TokenBucket bucket = t.Bucket(4.0, 1);
  CountingVlm inner;
  const RateLimitedVlm vlm(inner, bucket);
  EXPECT_EQ(vlm.Name(), "counting");
  EXPECT_EQ(vlm.Model(), "m1");
  VlmRequest request;
  request.stage = "objects";
  for (int i = 0; i < 3; ++i) EXPECT_EQ(vlm.Complete(request).text, "reply to objects");
  EXPECT_EQ(inner.calls, 3);
  EXPECT_EQ(t.sleeps.size(), 2u);
  EXPECT_DOUBLE_EQ(t.now, 100.5);
}

}  // namespace
}  // namespace spatialpin

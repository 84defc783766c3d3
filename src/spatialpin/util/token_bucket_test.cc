#include "spatialpin/util/token_bucket.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "spatialpin/util/fake_time_test.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using testing::FakeTime;

TEST(TokenBucket, SpacesRequestsAtTheRateAfterTheBurst) {
  FakeTime t;
  TokenBucket bucket = t.Bucket(2.0, 1);
  for (int i = 0; i < 5; ++i) bucket.Acquire();
  // The first token is there; each further one comes 1/rate later.
  ASSERT_EQ(t.sleeps.size(), 4u);
  for (double s : t.sleeps) EXPECT_DOUBLE_EQ(s, 0.5);
  EXPECT_DOUBLE_EQ(t.now, 102.0);
}

TEST(TokenBucket, IdleTimeRefillsUpToTheBurstOnly) {
  FakeTime t;
  TokenBucket bucket = t.Bucket(1.0, 3);
  for (int i = 0; i < 3; ++i) bucket.Acquire();
  EXPECT_TRUE(t.sleeps.empty());
  EXPECT_FALSE(bucket.TryAcquire());
  t.now += 60;  // a long idle spell buys three tokens, not sixty
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(bucket.TryAcquire());
  EXPECT_FALSE(bucket.TryAcquire());
  t.now += 0.5;
  EXPECT_FALSE(bucket.TryAcquire());  // half a token
  bucket.Acquire();
  ASSERT_EQ(t.sleeps.size(), 1u);
  EXPECT_DOUBLE_EQ(t.sleeps[0], 0.5);
}

TEST(TokenBucket, ConcurrentWaitersEachReserveTheirOwnSlot) {
  // The clock stands still, so the k-th request past the burst must wait
  // k / rate whichever thread makes it: the waits are exactly 1..N-1 halves.
  std::mutex m;
  std::vector<double> sleeps;
  TokenBucket bucket(2.0, 1, [] { return 0.0; }, [&](double s) {
    std::lock_guard<std::mutex> lock(m);
    sleeps.push_back(s);
  });
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&] {
      for (int k = 0; k < 5; ++k) bucket.Acquire();
    });
  for (auto& th : threads) th.join();
  ASSERT_EQ(sleeps.size(), 39u);
  std::sort(sleeps.begin(), sleeps.end());
  for (int k = 1; k <= 39; ++k) EXPECT_DOUBLE_EQ(sleeps[k - 1], k * 0.5);
}

TEST(TokenBucket, RejectsANonPositiveRateOrBurst) {
  EXPECT_THAT(testing::ErrorOf([] { TokenBucket(0); }), ::testing::HasSubstr("must be positive"));
  EXPECT_THAT(testing::ErrorOf([] { TokenBucket(-1); }), ::testing::HasSubstr("must be positive"));
  EXPECT_THAT(testing::ErrorOf([] { TokenBucket(1, 0.5); }), ::testing::HasSubstr("burst"));
}

}  // namespace
}  // namespace spatialpin

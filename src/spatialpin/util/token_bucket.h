#pragma once

#include <functional>
#include <mutex>

namespace spatialpin {

// A token-bucket rate limiter shared by the threads of a batch: at most
// `burst` requests at once after an idle spell, `rate_per_s` on average.
// Each Acquire takes a token; when none is left it reserves the next one
// (the count goes negative) and sleeps until that token's time, outside the
// lock, so waiters are served in arrival order and none is lost to a race.
// The clock and the sleep are injectable so tests run on a fake clock.
class TokenBucket {
 public:
  using Clock = std::function<double()>;             // monotonic seconds
  using Sleep = std::function<void(double seconds)>;

  // Throws spatialpin::Error unless rate_per_s > 0 and burst >= 1.
  explicit TokenBucket(double rate_per_s, double burst = 1, Clock clock = SteadySeconds, Sleep sleep = SleepFor);

  void Acquire();      // blocks until a token is available
  bool TryAcquire();   // takes a token only when one is available now

  double rate_per_s() const { return rate_; }

  static double SteadySeconds();
  static void SleepFor(double seconds);

 private:
  void Refill(double now);  // with mutex_ held

  const double rate_, burst_;
  const Clock clock_;
  const Sleep sleep_;
  std::mutex mutex_;
  double tokens_;
  double last_;
};

}  // namespace spatialpin

#include "spatialpin/util/token_bucket.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

TokenBucket::TokenBucket(double rate_per_s, double burst, Clock clock, Sleep sleep)
    : rate_(rate_per_s), burst_(burst), clock_(std::move(clock)), sleep_(std::move(sleep)) {
  if (!(rate_per_s > 0)) throw Error(fmt::format("rate limit: {} requests per second must be positive", rate_per_s));
  if (!(burst >= 1)) throw Error(fmt::format("rate limit: burst {} must be at least 1", burst));
  tokens_ = burst_;
  last_ = clock_();
}

void TokenBucket::Refill(double now) {
  tokens_ = std::min(burst_, tokens_ + (now - last_) * rate_);
  last_ = now;
}

void TokenBucket::Acquire() {
  double wait_s = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Refill(clock_());
    tokens_ -= 1;
    if (tokens_ < 0) wait_s = -tokens_ / rate_;
  }
  if (wait_s > 0) sleep_(wait_s);
}

bool TokenBucket::TryAcquire() {
  std::lock_guard<std::mutex> lock(mutex_);
  Refill(clock_());
  if (tokens_ < 1) return false;
  tokens_ -= 1;
  return true;
}

double TokenBucket::SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void TokenBucket::SleepFor(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

}  // namespace spatialpin

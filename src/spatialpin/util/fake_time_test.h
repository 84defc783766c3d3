#pragma once

#include <vector>

#include "spatialpin/util/token_bucket.h"

namespace spatialpin::testing {

// A clock that only moves when the bucket sleeps.
struct FakeTime {
  double now = 100;
  std::vector<double> sleeps;
  TokenBucket Bucket(double rate, double burst) {
    return TokenBucket(rate, burst, [this] { return now; }, [this](double s) {
      sleeps.push_back(s);
      now += s;
    });
  }
};

}  // namespace spatialpin::testing

#include "spatialpin/util/parallel.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace spatialpin {

int DefaultThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

void ParallelFor(int n, int threads, const std::function<void(int, int)>& body) {
  if (n <= 0) return;
  const int t = std::clamp(threads > 0 ? threads : DefaultThreads(), 1, n);
  if (t == 1) {
    body(0, n);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(t);
  for (int i = 0; i < t; ++i) {
    const int begin = static_cast<int>(static_cast<long>(n) * i / t);
    const int end = static_cast<int>(static_cast<long>(n) * (i + 1) / t);
    pool.emplace_back([&, i, begin, end] {
      try {
        body(begin, end);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace spatialpin

#pragma once

#include <functional>

namespace spatialpin {

// Splits [0, n) into contiguous chunks run on up to `threads` threads (0 = all
// cores). Chunks are fixed by n and the thread count, so results written per
// index are deterministic.
void ParallelFor(int n, int threads, const std::function<void(int begin, int end)>& body);

int DefaultThreads();

}  // namespace spatialpin

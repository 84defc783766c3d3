#pragma once

#include <cstddef>

namespace spatialpin {

// More objects than this in one frame are refused before their masks are
// allocated (a 16-bit index of 65,535 ids would need one full image each) and
// before any per-object work (1,000 boxes once ran over 120 s and 3 GB).
inline constexpr std::size_t kMaxFrameObjects = 256;

}  // namespace spatialpin

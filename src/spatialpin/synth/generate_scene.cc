#include <algorithm>

#include <fmt/format.h>

#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/util/error.h"

namespace spatialpin::synth {

GeneratedScene GenerateScene(uint64_t seed, int index, const SynthOptions& options) {
  constexpr int kSceneAttempts = 30;
  const int min_px = std::max(20, static_cast<int>(2e-4 * options.width * options.height));
  for (int attempt = 0; attempt < kSceneAttempts; ++attempt) {
    GeneratedScene g;
    g.scene = SampleScene(seed, index, attempt, options);
    g.exact = RenderScene(g.scene);
    g.truth = ComputeTruth(g.scene, g.exact);
    const bool all_seen = std::all_of(g.truth.begin(), g.truth.end(), [&](const ObjectTruth& t) {
      return t.visible_px >= min_px && t.visible_fraction >= kMinVisibleFraction;
    });
    if (all_seen) return g;
  }
  throw Error(fmt::format("synth: scene {} (seed {}): every one of {} layouts hides an object; try a larger image",
                          index, seed, kSceneAttempts));
}

}  // namespace spatialpin::synth

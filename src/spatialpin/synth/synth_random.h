#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace spatialpin::synth {

// Draws from std::mt19937_64 through our own transforms rather than the
// standard distributions, whose algorithms differ between standard libraries:
// the same seed gives the same scenes with any toolchain.
class SynthRng {
 public:
  explicit SynthRng(uint64_t seed) : engine_(seed) {}

  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Integer in [lo, hi], both inclusive.
  int Int(int lo, int hi) { return lo + static_cast<int>(Uniform01() * (hi - lo + 1)); }
  bool Chance(double p) { return Uniform01() < p; }
  double Normal() {  // Box–Muller, one value per call
    const double u1 = 1.0 - Uniform01(), u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

// Independent stream per (seed, scene, purpose): SplitMix64 finaliser over the parts.
inline uint64_t MixSeed(uint64_t seed, uint64_t a, uint64_t b = 0) {
  uint64_t z = seed;
  for (uint64_t part : {a, b}) {
    z += 0x9E3779B97F4A7C15ull + part * 0xD1B54A32D192ED03ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
  }
  return z;
}

}  // namespace spatialpin::synth

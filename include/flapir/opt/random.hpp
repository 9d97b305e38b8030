// Counter-based random numbers: the stream of (seed, generation, individual) is a pure
// function of those three numbers, so results do not depend on thread count or on where a run
// was interrupted and resumed.
#pragma once

#include <cstdint>

namespace flapir::opt {

// SplitMix64 (Steele, Lea & Flood 2014) seeded from a hash of its key.
class Random {
 public:
  Random(std::uint64_t seed, std::uint64_t generation, std::uint64_t individual)
      : state_(mix(mix(mix(seed) ^ generation) ^ (individual + 0x9E3779B97F4A7C15ULL))) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    return mix(z);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), 1 <= n < 2^32 (bias below n 2^-53).
  std::uint64_t below(std::uint64_t n) {
    const auto k = static_cast<std::uint64_t>(uniform() * static_cast<double>(n));
    return k < n ? k : n - 1;
  }
  // Standard normal (Box-Muller).
  double normal();

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

}  // namespace flapir::opt

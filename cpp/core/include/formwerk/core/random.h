// The project's own seeded generator: identical sequences in native and wasm builds (std
// distributions differ between libstdc++ and libc++, so Formwerk never uses them).
#pragma once
#include <cstdint>

namespace formwerk {

// SplitMix64-seeded xoshiro256** generator.
class Random {
 public:
  explicit Random(uint64_t seed = 1);
  uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n); n > 0.
  uint64_t below(uint64_t n);

 private:
  uint64_t s_[4];
};

}  // namespace formwerk

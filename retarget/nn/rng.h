// A seeded PCG32 generator with its own uniform and normal distributions, so results never depend on
// the standard library's <random> implementation.
#pragma once

#include <cstdint>

namespace p2m::nn {

// SplitMix64's finaliser: turns related seeds (a seed and a step number) into unrelated ones.
inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed = 0x853c49e6748fea9bULL, uint64_t stream = 0xda3e39cb94b95bdbULL);
  uint32_t next_u32();
  float uniform();                    // [0, 1), 24 random bits
  float uniform(float lo, float hi);  // [lo, hi)
  float normal();                     // N(0, 1), Box-Muller in double
  uint32_t below(uint32_t n);         // uniform integer in [0, n), unbiased

 private:
  uint64_t state_, inc_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace p2m::nn

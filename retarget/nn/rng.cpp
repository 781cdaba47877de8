// PCG32 (XSH-RR) after O'Neill's description, and the distributions built on it.
#include "retarget/nn/rng.h"

#include <cmath>

namespace p2m::nn {

Rng::Rng(uint64_t seed, uint64_t stream) : state_(0), inc_((stream << 1u) | 1u) {
  next_u32();
  state_ += seed;
  next_u32();
}

uint32_t Rng::next_u32() {
  uint64_t old = state_;
  state_ = old * 6364136223846793005ULL + inc_;
  uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
  uint32_t rot = static_cast<uint32_t>(old >> 59u);
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

float Rng::uniform() { return static_cast<float>(next_u32() >> 8) * (1.0f / 16777216.0f); }

float Rng::uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }

float Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return static_cast<float>(spare_);
  }
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  double u1 = (static_cast<double>(next_u32()) + 1.0) * (1.0 / 4294967296.0);  // (0, 1]: log is finite
  double u2 = static_cast<double>(next_u32()) * (1.0 / 4294967296.0);
  double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return static_cast<float>(r * std::cos(kTwoPi * u2));
}

uint32_t Rng::below(uint32_t n) {
  if (n <= 1) return 0;
  uint32_t threshold = (0u - n) % n;  // rejects the short last interval
  for (;;) {
    uint32_t r = next_u32();
    if (r >= threshold) return r % n;
  }
}

}  // namespace p2m::nn

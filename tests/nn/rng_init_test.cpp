// The seeded RNG against PCG32's published reference stream, its distributions' moments, and the
// PyTorch-compatible initialisers' bounds.
#include <doctest/doctest.h>

#include <cmath>

#include "retarget/nn/init.h"
#include "retarget/nn/rng.h"

namespace p2m::nn {
namespace {

TEST_CASE("PCG32 reproduces the reference stream for seed 42, stream 54") {
  Rng r(42, 54);  // pcg32-demo output from the PCG reference implementation
  uint32_t want[6] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (uint32_t w : want) CHECK(r.next_u32() == w);
}

TEST_CASE("uniform lies in 0..1 with mean 1/2 and variance 1/12") {
  Rng r(1);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    float u = r.uniform();
    REQUIRE(u >= 0.0f);
    REQUIRE(u < 1.0f);
    s += u;
    s2 += double(u) * u;
  }
  CHECK(s / n == doctest::Approx(0.5).epsilon(0.01));
  CHECK(s2 / n - (s / n) * (s / n) == doctest::Approx(1.0 / 12).epsilon(0.02));
}

TEST_CASE("normal has mean 0, variance 1 and the Gaussian tail mass") {
  Rng r(2);
  double s = 0, s2 = 0;
  int beyond2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    double z = r.normal();
    s += z;
    s2 += z * z;
    beyond2 += std::fabs(z) > 2.0;
  }
  CHECK(std::fabs(s / n) < 0.01);
  CHECK(s2 / n == doctest::Approx(1.0).epsilon(0.02));
  CHECK(double(beyond2) / n == doctest::Approx(0.0455).epsilon(0.05));
}

TEST_CASE("below is in range and unbiased over a small modulus") {
  Rng r(3);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) counts[r.below(3)]++;
  for (int c : counts) CHECK(c == doctest::Approx(10000).epsilon(0.05));
}

TEST_CASE("the same seed gives the same stream and another seed another") {
  Rng a(9), b(9), c(10);
  bool all_same = true, any_diff = false;
  for (int i = 0; i < 100; ++i) {
    uint32_t x = a.next_u32();
    all_same = all_same && x == b.next_u32();
    any_diff = any_diff || x != c.next_u32();
  }
  CHECK(all_same);
  CHECK(any_diff);
}

TEST_CASE("Kaiming-uniform with a = sqrt(5) spans +-1/sqrt(fan_in), as PyTorch's Conv1d and Linear") {
  Rng r(4);
  Tensor w = Tensor::empty({64, 90});
  kaiming_uniform_(w, 90, r);
  float bound = 1.0f / std::sqrt(90.0f), lo = 1, hi = -1;
  double s2 = 0;
  for (float v : w.to_vector()) lo = std::min(lo, v), hi = std::max(hi, v), s2 += double(v) * v;
  CHECK(lo >= -bound);
  CHECK(hi <= bound);
  CHECK(hi > 0.98f * bound);  // the whole interval is used
  CHECK(s2 / w.numel() == doctest::Approx(bound * bound / 3.0).epsilon(0.05));
}

TEST_CASE("bias init spans +-1/sqrt(fan_in)") {
  Rng r(5);
  Tensor b = Tensor::empty({4000});
  bias_uniform_(b, 16, r);
  float lo = 1, hi = -1;
  for (float v : b.to_vector()) lo = std::min(lo, v), hi = std::max(hi, v);
  CHECK(lo >= -0.25f);
  CHECK(hi <= 0.25f);
  CHECK(lo < -0.24f);
}

}  // namespace
}  // namespace p2m::nn

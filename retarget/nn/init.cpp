// Initialisers: one pass in element order, so a seed fixes every value.
#include "retarget/nn/init.h"

#include <cmath>

namespace p2m::nn {

void uniform_(Tensor& t, float lo, float hi, Rng& rng) {
  float* p = t.data();
  for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = rng.uniform(lo, hi);
}

void normal_(Tensor& t, float mean, float std, Rng& rng) {
  float* p = t.data();
  for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = mean + std * rng.normal();
}

void kaiming_uniform_(Tensor& t, int fan_in, Rng& rng, float a) {
  P2M_NN_CHECK(fan_in > 0, "kaiming_uniform_", "fan_in must be positive; found " + std::to_string(fan_in));
  double gain = std::sqrt(2.0 / (1.0 + double(a) * a));
  float bound = static_cast<float>(gain * std::sqrt(3.0 / fan_in));
  uniform_(t, -bound, bound, rng);
}

void bias_uniform_(Tensor& t, int fan_in, Rng& rng) {
  P2M_NN_CHECK(fan_in > 0, "bias_uniform_", "fan_in must be positive; found " + std::to_string(fan_in));
  float bound = static_cast<float>(1.0 / std::sqrt(double(fan_in)));
  uniform_(t, -bound, bound, rng);
}

}  // namespace p2m::nn

// Initialisers matching PyTorch's defaults (Conv1d / Linear: Kaiming-uniform with a = sqrt(5), bias
// U(+-1/sqrt(fan_in))), filling tensors in place from our own Rng.
#pragma once

#include "retarget/nn/rng.h"
#include "retarget/nn/tensor.h"

namespace p2m::nn {

void uniform_(Tensor& t, float lo, float hi, Rng& rng);
void normal_(Tensor& t, float mean, float std, Rng& rng);
// U(+-gain * sqrt(3 / fan_in)), gain = sqrt(2 / (1 + a^2)); a = sqrt(5) gives U(+-1/sqrt(fan_in)).
void kaiming_uniform_(Tensor& t, int fan_in, Rng& rng, float a = 2.2360679774997896f);
void bias_uniform_(Tensor& t, int fan_in, Rng& rng);  // U(+-1/sqrt(fan_in))

}  // namespace p2m::nn

// Per-thread float buffers that only grow, for kernels' temporary rows: no allocation (and no
// page faults) in steady state. Each use has its own slot, so buffers alive at the same time
// never alias; what a caller reads it has written (contents persist between calls, unspecified).
#pragma once

#include <cstddef>
#include <vector>

namespace p2m::nn {

enum class ThreadBuffer {
  kPhasedInput,       // block conv: the input split into stride phases
  kPaddedOutputGrad,  // block conv: the output gradient padded to whole vectors
  kPhasedInputGrad,   // block conv: the input gradient accumulated per stride phase
  kIm2col,            // block conv: tap rows of the strided weight gradient
  kForwardTile,       // block conv forward: one register tile's outputs
  kInputGradTile,     // block conv input gradient: one register tile's outputs
  kInputGradWeights,  // block conv input gradient: the transposed weights of one block
  kBf16Input,         // bf16 products: the conv's input (or a product's right side) rounded to bf16
  kBf16Weights,       // bf16 products: the weights (or a product's left side) rounded to bf16
  kBf16InputGradWeights,  // bf16 block conv input gradient: one block's transposed weight pairs
  kBf16OutputGrad,    // bf16 block conv weight gradient: the output gradient rounded to bf16
  kBf16WeightRows,    // bf16 products: a block of a Linear weight's rows rounded to bf16, before pairing
  kCount
};

// At least `n` floats of this thread's buffer `slot`.
inline float* thread_buffer(ThreadBuffer slot, size_t n) {
  thread_local std::vector<float> buffers[static_cast<int>(ThreadBuffer::kCount)];
  std::vector<float>& b = buffers[static_cast<int>(slot)];
  if (b.size() < n) b.resize(n);
  return b.data();
}

}  // namespace p2m::nn

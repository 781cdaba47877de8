// Block-masked 1-D convolution (the skeleton convolution): output channel block o reads only the input
// channel blocks listed for it; only those weight blocks are stored and computed. A dense conv1d is the
// case of one block each way. Its input- and weight-gradient forms are ops too (double backward).
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "retarget/nn/tensor.h"

namespace p2m::nn {

struct BlockConvSpec {
  int n_in_blocks = 0, c_in = 0;    // input channels  = n_in_blocks * c_in
  int n_out_blocks = 0, c_out = 0;  // output channels = n_out_blocks * c_out
  int kernel = 1, stride = 1;
  std::vector<std::vector<int>> reads;  // per output block: the input blocks it reads, ascending
};

// The validated, immutable plan. Weight storage: output block o owns floats
// [weight_offset(o), weight_offset(o) + c_out * fan_in(o)), laid out [c_out][listed block l][c_in][K].
class BlockConvPlan {
 public:
  static std::shared_ptr<const BlockConvPlan> make(BlockConvSpec spec);  // aborts on an inconsistent spec
  static std::shared_ptr<const BlockConvPlan> dense(int c_in, int c_out, int kernel, int stride);

  const BlockConvSpec& spec() const { return spec_; }
  int in_channels() const { return spec_.n_in_blocks * spec_.c_in; }
  int out_channels() const { return spec_.n_out_blocks * spec_.c_out; }
  int64_t weight_count() const { return offsets_.back(); }
  int64_t weight_offset(int out_block) const { return offsets_[out_block]; }
  int fan_in(int out_block) const { return static_cast<int>(spec_.reads[out_block].size()) * spec_.c_in * spec_.kernel; }
  int out_length(int t_in) const { return (t_in - spec_.kernel) / spec_.stride + 1; }
  // For input block i: (output block, position of i in that block's reads), ascending by output block.
  const std::vector<std::pair<int, int>>& readers(int in_block) const { return readers_[in_block]; }
  // Multiply-adds of one forward pass (the unmasked work).
  int64_t forward_macs(int batch, int t_out) const;

 private:
  BlockConvSpec spec_;
  std::vector<int64_t> offsets_;
  std::vector<std::vector<std::pair<int, int>>> readers_;
};
using BlockConvPlanPtr = std::shared_ptr<const BlockConvPlan>;

// x [B, C_in, T_in] -> [B, C_out, (T_in - K) / stride + 1]; no padding ("valid"), no bias. w: [weight_count].
Tensor block_conv1d(const Tensor& x, const Tensor& w, const BlockConvPlanPtr& plan);
// The transposed convolution: gradient of block_conv1d with respect to x, for an input of length t_in.
Tensor block_conv1d_input_grad(const Tensor& d_y, const Tensor& w, const BlockConvPlanPtr& plan, int t_in);
// Gradient of block_conv1d with respect to w: [weight_count].
Tensor block_conv1d_weight_grad(const Tensor& d_y, const Tensor& x, const BlockConvPlanPtr& plan);

// Reflect padding of `pad` each side, block conv, and bias [C_out] (may be undefined).
Tensor skeleton_conv(const Tensor& x, const Tensor& w, const Tensor& bias, const BlockConvPlanPtr& plan, int pad);
// PyTorch-style Conv1d with reflect padding: w [C_out, C_in, K], bias [C_out] (may be undefined).
Tensor conv1d(const Tensor& x, const Tensor& w, const Tensor& bias, int stride, int pad);

}  // namespace p2m::nn

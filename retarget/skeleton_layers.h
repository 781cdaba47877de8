// The skeleton-aware layers (docs/method.md §3) on p2m::nn: masked block convolution over slot
// neighbourhoods, mean pooling of slot groups and copy unpooling. Tensors are [B, slots * c, T].
#pragma once

#include <string>
#include <vector>

#include "retarget/nn/block_conv.h"
#include "retarget/nn/group_map.h"
#include "retarget/nn/params.h"
#include "retarget/nn/rng.h"
#include "retarget/nn/tensor.h"

namespace p2m::retarget {

// Conv1d over slots whose output slot i reads only input slots neighbours[i]. Only those weight
// blocks exist; each output block is initialised over its real fan-in |N(i)| * c_in * K
// (Kaiming-uniform with a = sqrt(5), i.e. U(+-1/sqrt(fan_in)); bias likewise), as a masked
// PyTorch Conv1d re-initialised per block would be.
class SkeletonConv {
 public:
  SkeletonConv() = default;
  SkeletonConv(nn::ParamStore& store, const std::string& name, const std::vector<std::vector<int>>& neighbours,
               int c_in, int c_out, int kernel, int stride, nn::Rng& rng);
  // x [B, slots * c_in, T] -> [B, slots * c_out, T / stride] (reflect padding (K - 1) / 2).
  nn::Tensor forward(const nn::Tensor& x) const;
  int slots() const { return plan_->spec().n_out_blocks; }
  int c_out() const { return plan_->spec().c_out; }
  const nn::BlockConvPlanPtr& plan() const { return plan_; }
  const nn::Tensor& weight() const { return weight_; }
  const nn::Tensor& bias() const { return bias_; }

 private:
  nn::BlockConvPlanPtr plan_;
  nn::Tensor weight_, bias_;
  int pad_ = 0;
};

// Output slot g = mean of its members' input slots.
class SkeletonPool {
 public:
  SkeletonPool() = default;
  SkeletonPool(int in_slots, int channels, const std::vector<std::vector<int>>& groups);
  nn::Tensor forward(const nn::Tensor& x) const { return nn::group_map(x, plan_); }

 private:
  nn::GroupMapPlanPtr plan_;
};

// The adjoint shape of SkeletonPool: every member slot gets a copy of its group's slot.
class SkeletonUnpool {
 public:
  SkeletonUnpool() = default;
  SkeletonUnpool(int out_slots, int channels, const std::vector<std::vector<int>>& groups);
  nn::Tensor forward(const nn::Tensor& x) const { return nn::group_map(x, plan_); }

 private:
  nn::GroupMapPlanPtr plan_;
};

}  // namespace p2m::retarget

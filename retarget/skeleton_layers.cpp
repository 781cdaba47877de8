// Skeleton convolution, pooling and unpooling as thin owners of p2m::nn plans and parameters.
#include "retarget/skeleton_layers.h"

#include "engine/check.h"
#include <cmath>

#include "retarget/nn/ops.h"

namespace p2m::retarget {

SkeletonConv::SkeletonConv(nn::ParamStore& store, const std::string& name,
                           const std::vector<std::vector<int>>& neighbours, int c_in, int c_out, int kernel,
                           int stride, nn::Rng& rng) {
  P2M_CHECK(kernel % 2 == 1, "SkeletonConv: use an odd kernel so reflect padding keeps T / stride frames");
  nn::BlockConvSpec spec;
  spec.n_in_blocks = static_cast<int>(neighbours.size());
  spec.n_out_blocks = spec.n_in_blocks;
  spec.c_in = c_in;
  spec.c_out = c_out;
  spec.kernel = kernel;
  spec.stride = stride;
  spec.reads = neighbours;
  plan_ = nn::BlockConvPlan::make(spec);
  pad_ = (kernel - 1) / 2;
  weight_ = store.add(name + ".weight", nn::Shape{static_cast<int>(plan_->weight_count())});
  bias_ = store.add(name + ".bias", nn::Shape{plan_->out_channels()});
  // Per output block: PyTorch's default bound 1/sqrt(fan_in), with the fan-in the mask leaves.
  for (int o = 0; o < spec.n_out_blocks; ++o) {
    const float bound = 1.0f / std::sqrt(static_cast<float>(plan_->fan_in(o)));
    float* w = weight_.data() + plan_->weight_offset(o);
    for (int64_t k = 0, n = int64_t(c_out) * plan_->fan_in(o); k < n; ++k) w[k] = rng.uniform(-bound, bound);
  }
  for (int o = 0; o < spec.n_out_blocks; ++o) {
    const float bound = 1.0f / std::sqrt(static_cast<float>(plan_->fan_in(o)));
    for (int co = 0; co < c_out; ++co) bias_.data()[o * c_out + co] = rng.uniform(-bound, bound);
  }
}

nn::Tensor SkeletonConv::forward(const nn::Tensor& x) const {
  return nn::skeleton_conv(x, weight_, bias_, plan_, pad_);
}

SkeletonPool::SkeletonPool(int in_slots, int channels, const std::vector<std::vector<int>>& groups)
    : plan_(nn::GroupMapPlan::mean_pool(in_slots, channels, groups)) {}

SkeletonUnpool::SkeletonUnpool(int out_slots, int channels, const std::vector<std::vector<int>>& groups)
    : plan_(nn::GroupMapPlan::copy_unpool(out_slots, channels, groups)) {}

}  // namespace p2m::retarget

// The history pool: per-window copies, replacement decided by the caller's Rng.
#include "retarget/history_pool.h"

#include <algorithm>

namespace p2m::retarget {

nn::Tensor WindowPool::query(const nn::Tensor& fakes, nn::Rng& rng) {
  if (capacity_ <= 0) return fakes.detach();
  const int b = fakes.dim(0);
  const int64_t per = fakes.numel() / b;
  nn::Tensor out = nn::Tensor::empty(fakes.shape());
  for (int i = 0; i < b; ++i) {
    const float* src = fakes.data() + i * per;
    float* dst = out.data() + i * per;
    if (!windows_.empty() && static_cast<int64_t>(windows_[0].size()) != per) windows_.clear();  // new shape
    if (size() < capacity_) {
      windows_.emplace_back(src, src + per);
      std::copy(src, src + per, dst);
    } else if (rng.uniform() < probability_) {
      std::vector<float>& slot = windows_[rng.below(static_cast<uint32_t>(windows_.size()))];
      std::copy(slot.begin(), slot.end(), dst);
      std::copy(src, src + per, slot.begin());
    } else {
      std::copy(src, src + per, dst);
    }
  }
  return out;
}

}  // namespace p2m::retarget

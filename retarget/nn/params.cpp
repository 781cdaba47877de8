// The contiguous parameter buffers and the Adam loop over them.
#include "retarget/nn/params.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "retarget/nn/parallel.h"

namespace p2m::nn {

void ParamStore::reserve(int64_t n) {
  if (n <= capacity_) return;
  int64_t cap = std::max<int64_t>(n, 2 * capacity_);
  std::shared_ptr<float> v = alloc_floats(cap), g = alloc_floats(cap);
  if (size_) {
    std::memcpy(v.get(), values_.get(), sizeof(float) * size_);
    std::memcpy(g.get(), grads_.get(), sizeof(float) * size_);
  }
  values_ = v;
  grads_ = g;
  capacity_ = cap;
  for (size_t i = 0; i < params_.size(); ++i) {  // re-point every parameter at the new buffers
    TensorImpl* impl = params_[i].impl();
    impl->data = std::shared_ptr<float>(values_, values_.get() + offsets_[i]);
    impl->grad = std::shared_ptr<float>(grads_, grads_.get() + offsets_[i]);
  }
}

Tensor ParamStore::add(const std::string& name, const Shape& shape) {
  int64_t n = shape.numel();
  reserve(size_ + n);
  std::fill_n(values_.get() + size_, n, 0.0f);
  std::fill_n(grads_.get() + size_, n, 0.0f);
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = shape;
  impl->data = std::shared_ptr<float>(values_, values_.get() + size_);
  impl->grad = std::shared_ptr<float>(grads_, grads_.get() + size_);
  impl->requires_grad = true;
  Tensor t(std::move(impl));
  params_.push_back(t);
  names_.push_back(name);
  offsets_.push_back(size_);
  size_ += n;
  return t;
}

void ParamStore::zero_grad() {
  float* g = grads_.get();
  // Millions of floats every step: split across the pool like Adam's update.
  parallel_for(size_, [&](int64_t s, int64_t e) { std::fill(g + s, g + e, 0.0f); }, 1 << 15);
}

Adam::Adam(ParamStore& store, AdamOptions options) : store_(store), opt_(options) {}

void Adam::step() {
  int64_t n = store_.size();
  if (static_cast<int64_t>(m_.size()) != n) {
    m_.assign(n, 0.0f);
    v_.assign(n, 0.0f);
  }
  ++t_;
  const float b1 = opt_.beta1, b2 = opt_.beta2;
  const double bc1 = 1.0 - std::pow(double(b1), double(t_)), bc2 = 1.0 - std::pow(double(b2), double(t_));
  const float step_size = static_cast<float>(opt_.lr / bc1);
  const float inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(bc2));
  const float eps = opt_.eps;
  float* p = store_.values();
  const float* g = store_.grads();
  float* m = m_.data();
  float* v = v_.data();
  // Captured by value: the loop then vectorises (by reference, GCC reloads the pointers every iteration).
  parallel_for(n, [=](int64_t s, int64_t e) {
    for (int64_t i = s; i < e; ++i) {
      m[i] = b1 * m[i] + (1.0f - b1) * g[i];
      v[i] = b2 * v[i] + (1.0f - b2) * g[i] * g[i];
      p[i] -= step_size * m[i] / (std::sqrt(v[i]) * inv_sqrt_bc2 + eps);
    }
  }, 1 << 15);
}

}  // namespace p2m::nn

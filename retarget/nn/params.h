// ParamStore: every parameter of a model in one contiguous buffer of values and one of gradients, so
// zero-grad is one fill, the optimiser one loop and a checkpoint a header plus one block. Adam keeps its
// moments the same way.
#pragma once

#include <string>
#include <vector>

#include "retarget/nn/tensor.h"

namespace p2m::nn {

class ParamStore {
 public:
  // A zero-filled leaf that requires grad; its data and grad alias the store's buffers. Add every
  // parameter before taking views (reshape) of any: growing the store moves the buffers.
  Tensor add(const std::string& name, const Shape& shape);

  const std::vector<Tensor>& params() const { return params_; }
  const std::vector<std::string>& names() const { return names_; }
  int64_t size() const { return size_; }  // floats
  float* values() { return values_.get(); }
  const float* values() const { return values_.get(); }
  float* grads() { return grads_.get(); }
  const float* grads() const { return grads_.get(); }
  void zero_grad();

 private:
  void reserve(int64_t n);
  std::vector<Tensor> params_;
  std::vector<std::string> names_;
  std::vector<int64_t> offsets_;
  std::shared_ptr<float> values_, grads_;
  int64_t size_ = 0, capacity_ = 0;
};

struct AdamOptions {
  float lr = 1e-3f, beta1 = 0.9f, beta2 = 0.999f, eps = 1e-8f;
};

// PyTorch's Adam (no weight decay, no amsgrad), over a whole ParamStore.
class Adam {
 public:
  Adam(ParamStore& store, AdamOptions options);
  void step();
  int64_t steps() const { return t_; }
  AdamOptions& options() { return opt_; }
  std::vector<float>& m() { return m_; }
  std::vector<float>& v() { return v_; }
  void set_steps(int64_t t) { t_ = t; }

 private:
  ParamStore& store_;
  AdamOptions opt_;
  std::vector<float> m_, v_;
  int64_t t_ = 0;
};

}  // namespace p2m::nn

// Tensor storage, construction and the leaf-gradient bookkeeping.
#include "retarget/nn/tensor.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "retarget/nn/autograd.h"

namespace p2m::nn {

Shape::Shape(std::initializer_list<int> dims) {
  P2M_NN_CHECK(dims.size() <= kMaxDims, "Shape", "at most 4 dimensions; found " + std::to_string(dims.size()));
  for (int d : dims) dim[rank++] = d;
}

Shape Shape::of(const std::vector<int>& dims) {
  P2M_NN_CHECK(dims.size() <= kMaxDims, "Shape", "at most 4 dimensions; found " + std::to_string(dims.size()));
  Shape s;
  for (int d : dims) s.dim[s.rank++] = d;
  return s;
}

int64_t Shape::numel() const {
  int64_t n = 1;
  for (int i = 0; i < rank; ++i) n *= dim[i];
  return n;
}

bool Shape::operator==(const Shape& o) const {
  if (rank != o.rank) return false;
  for (int i = 0; i < rank; ++i)
    if (dim[i] != o.dim[i]) return false;
  return true;
}

std::string Shape::str() const {
  std::string s = "[";
  for (int i = 0; i < rank; ++i) s += (i ? ", " : "") + std::to_string(dim[i]);
  return s + "]";
}

void fail(const char* op, const std::string& what) {
  std::fprintf(stderr, "p2m::nn::%s: %s\n", op, what.c_str());
  std::abort();
}

std::shared_ptr<float> alloc_floats(int64_t n) {
  std::shared_ptr<float[]> block = std::make_shared_for_overwrite<float[]>(static_cast<size_t>(std::max<int64_t>(n, 1)));
  return std::shared_ptr<float>(block, block.get());
}

Tensor Tensor::empty(const Shape& shape) {
  for (int i = 0; i < shape.rank; ++i)
    P2M_NN_CHECK(shape[i] >= 0, "Tensor::empty", "negative dimension in " + shape.str());
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = shape;
  impl->data = alloc_floats(shape.numel());
  return Tensor(std::move(impl));
}

Tensor Tensor::zeros(const Shape& shape) { return full(shape, 0.0f); }

Tensor Tensor::full(const Shape& shape, float value) {
  Tensor t = empty(shape);
  std::fill_n(t.data(), t.numel(), value);
  return t;
}

Tensor Tensor::from(const Shape& shape, const std::vector<float>& values) {
  P2M_NN_CHECK(static_cast<int64_t>(values.size()) == shape.numel(), "Tensor::from",
               "shape " + shape.str() + " needs " + std::to_string(shape.numel()) + " values; found " +
                   std::to_string(values.size()));
  Tensor t = empty(shape);
  std::copy(values.begin(), values.end(), t.data());
  return t;
}

int Tensor::dim(int axis) const {
  int r = rank();
  int a = axis < 0 ? axis + r : axis;
  P2M_NN_CHECK(a >= 0 && a < r, "Tensor::dim", "axis " + std::to_string(axis) + " out of range for " + shape().str());
  return shape()[a];
}

float Tensor::item() const {
  P2M_NN_CHECK(numel() == 1, "Tensor::item", "needs one element; found shape " + shape().str());
  return data()[0];
}

std::vector<float> Tensor::to_vector() const { return std::vector<float>(data(), data() + numel()); }

Tensor& Tensor::set_requires_grad(bool on) {
  P2M_NN_CHECK(is_leaf(), "Tensor::set_requires_grad", "only leaves; use detach() to make a new leaf");
  impl_->requires_grad = on;
  return *this;
}

Tensor Tensor::grad() const {
  if (!impl_->grad) return Tensor();
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = impl_->shape;
  impl->data = impl_->grad;
  return Tensor(std::move(impl));
}

void Tensor::zero_grad() {
  if (impl_->grad) std::fill_n(impl_->grad.get(), numel(), 0.0f);
}

Tensor Tensor::detach() const {
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = impl_->shape;
  impl->data = impl_->data;
  return Tensor(std::move(impl));
}

Tensor Tensor::clone() const {
  Tensor t = empty(shape());
  std::memcpy(t.data(), data(), sizeof(float) * static_cast<size_t>(numel()));
  return t;
}

}  // namespace p2m::nn

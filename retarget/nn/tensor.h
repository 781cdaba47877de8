// Tensor: a float32, row-major, contiguous array of up to 4 dimensions, and its place on the autodiff tape.
// A Tensor is a cheap handle; copies share data. Ops never modify their inputs.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

namespace p2m::nn {

constexpr int kMaxDims = 4;

struct Shape {
  std::array<int, kMaxDims> dim{};
  int rank = 0;

  Shape() = default;
  Shape(std::initializer_list<int> dims);
  static Shape of(const std::vector<int>& dims);
  int64_t numel() const;
  int operator[](int i) const { return dim[i]; }
  int& operator[](int i) { return dim[i]; }
  bool operator==(const Shape& o) const;
  bool operator!=(const Shape& o) const { return !(*this == o); }
  std::string str() const;  // "[2, 3, 4]"
};

// Aborts with "p2m::nn::<op>: <what>" : shape mismatches are programmer errors, not input errors.
[[noreturn]] void fail(const char* op, const std::string& what);
#define P2M_NN_CHECK(cond, op, what) \
  do {                               \
    if (!(cond)) ::p2m::nn::fail(op, what); \
  } while (0)

class Tensor;
struct Node;

struct TensorImpl {
  Shape shape;
  std::shared_ptr<float> data;    // shape.numel() floats, possibly aliasing a larger buffer
  std::shared_ptr<float> grad;    // leaves only: what backward() accumulated (null until then)
  std::shared_ptr<Node> grad_fn;  // null for leaves
  bool requires_grad = false;     // leaves only; a tensor with grad_fn always requires grad
};

// Allocates n floats (uninitialised).
std::shared_ptr<float> alloc_floats(int64_t n);

class Tensor {
 public:
  Tensor() = default;
  explicit Tensor(std::shared_ptr<TensorImpl> impl) : impl_(std::move(impl)) {}

  static Tensor empty(const Shape& shape);  // uninitialised
  static Tensor zeros(const Shape& shape);
  static Tensor full(const Shape& shape, float value);
  static Tensor ones(const Shape& shape) { return full(shape, 1.0f); }
  static Tensor scalar(float value) { return full(Shape{}, value); }
  static Tensor from(const Shape& shape, const std::vector<float>& values);

  bool defined() const { return impl_ != nullptr; }
  const Shape& shape() const { return impl_->shape; }
  int rank() const { return impl_->shape.rank; }
  int dim(int axis) const;  // negative counts from the end
  int64_t numel() const { return impl_->shape.numel(); }
  float* data() { return impl_->data.get(); }
  const float* data() const { return impl_->data.get(); }
  float item() const;  // the single element of a one-element tensor
  std::vector<float> to_vector() const;

  // Autodiff.
  bool requires_grad() const { return impl_ && (impl_->requires_grad || impl_->grad_fn); }
  Tensor& set_requires_grad(bool on);
  bool is_leaf() const { return !impl_->grad_fn; }
  Tensor grad() const;  // what backward() accumulated into this leaf (undefined if nothing yet)
  void zero_grad();
  Tensor detach() const;  // same data, no history
  Tensor clone() const;   // copied data, no history
  // Reverse mode from this one-element tensor: adds d(this)/d(leaf) into every leaf that requires grad.
  void backward() const;

  TensorImpl* impl() const { return impl_.get(); }
  const std::shared_ptr<TensorImpl>& impl_ptr() const { return impl_; }

 private:
  std::shared_ptr<TensorImpl> impl_;
};

}  // namespace p2m::nn

// A fixed linear map between two shapes with its adjoint: the backward of applying it is applying the
// adjoint and vice versa, so every data-movement op (permute, slice, pad, pool...) is twice differentiable.
#pragma once

#include <memory>

#include "retarget/nn/tensor.h"

namespace p2m::nn {

class LinearMap {
 public:
  LinearMap(Shape in, Shape out) : in_shape(in), out_shape(out) {}
  virtual ~LinearMap() = default;
  virtual const char* name() const = 0;
  virtual void forward(const float* x, float* y) const = 0;  // y = A x, y overwritten
  virtual void adjoint(const float* y, float* x) const = 0;  // x = A^T y, x overwritten
  const Shape in_shape, out_shape;
};

// y = A x (or A^T x with adjoint), recorded on the tape.
Tensor apply_map(const std::shared_ptr<const LinearMap>& map, const Tensor& x, bool adjoint = false);

int normalize_axis(int axis, int rank, const char* op);

}  // namespace p2m::nn

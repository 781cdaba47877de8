// Differentiable ops on Tensors. Each records its backward (itself made of these ops) when an input
// requires grad, so gradients of gradients work. Shape errors abort naming the op and both shapes.
#pragma once

#include <vector>

#include "retarget/nn/tensor.h"

namespace p2m::nn {

// ---- elementwise, with numpy broadcasting (dimensions aligned from the right; 1 stretches) ----
Tensor add(const Tensor& a, const Tensor& b);
Tensor sub(const Tensor& a, const Tensor& b);
Tensor mul(const Tensor& a, const Tensor& b);
Tensor div(const Tensor& a, const Tensor& b);
Tensor neg(const Tensor& x);
Tensor add_scalar(const Tensor& x, float s);
Tensor mul_scalar(const Tensor& x, float s);
Tensor square(const Tensor& x);
Tensor abs(const Tensor& x);
Tensor sqrt(const Tensor& x);
Tensor pow(const Tensor& x, float p);  // x^p; for non-integer p keep x > 0
Tensor exp(const Tensor& x);
Tensor log(const Tensor& x);
Tensor leaky_relu(const Tensor& x, float negative_slope);

inline Tensor operator+(const Tensor& a, const Tensor& b) { return add(a, b); }
inline Tensor operator-(const Tensor& a, const Tensor& b) { return sub(a, b); }
inline Tensor operator*(const Tensor& a, const Tensor& b) { return mul(a, b); }
inline Tensor operator/(const Tensor& a, const Tensor& b) { return div(a, b); }
inline Tensor operator-(const Tensor& x) { return neg(x); }
inline Tensor operator+(const Tensor& a, float s) { return add_scalar(a, s); }
inline Tensor operator+(float s, const Tensor& a) { return add_scalar(a, s); }
inline Tensor operator-(const Tensor& a, float s) { return add_scalar(a, -s); }
inline Tensor operator-(float s, const Tensor& a) { return add_scalar(neg(a), s); }
inline Tensor operator*(const Tensor& a, float s) { return mul_scalar(a, s); }
inline Tensor operator*(float s, const Tensor& a) { return mul_scalar(a, s); }
inline Tensor operator/(const Tensor& a, float s) { return mul_scalar(a, 1.0f / s); }

// ---- reductions (accumulated in double, in a fixed order) ----
Tensor sum(const Tensor& x);   // all elements -> shape []
Tensor mean(const Tensor& x);  // all elements -> shape []
Tensor sum(const Tensor& x, int axis, bool keepdim = false);
Tensor mean(const Tensor& x, int axis, bool keepdim = false);
Tensor sum_to(const Tensor& x, const Shape& shape);  // sums the broadcast dimensions away (adjoint of expand)
Tensor expand(const Tensor& x, const Shape& shape);  // broadcasts x to shape
// sqrt(sum(x^2, axis) + eps): eps > 0 keeps the gradient finite at 0.
Tensor norm(const Tensor& x, int axis, bool keepdim = false, float eps = 0.0f);
// x / sqrt(sum(x^2, axis) + eps).
Tensor normalize(const Tensor& x, int axis, float eps = 1e-12f);

// ---- shape and data movement (all linear; their adjoints are ops too) ----
Tensor reshape(const Tensor& x, const Shape& shape);  // one dimension may be -1; shares data
Tensor permute(const Tensor& x, const std::vector<int>& order);  // y.dim[i] = x.dim[order[i]]
Tensor transpose(const Tensor& x, int a, int b);
Tensor slice(const Tensor& x, int axis, int begin, int end);  // [begin, end) along axis
Tensor concat(const std::vector<Tensor>& xs, int axis);
Tensor stack(const std::vector<Tensor>& xs, int axis);  // new axis
Tensor index_select(const Tensor& x, int axis, const std::vector<int>& index);  // gather along axis
Tensor cumsum(const Tensor& x, int axis);
Tensor pad_reflect(const Tensor& x, int pad);  // last axis, both sides, like torch 'reflect' (pad < T)
Tensor upsample2_linear(const Tensor& x);      // last axis x2, linear, align_corners = false

// ---- products ----
// a [..., n, k] x b [..., k, m]; batch dimensions equal, or b is 2-D and shared by every batch.
Tensor matmul(const Tensor& a, const Tensor& b);
// op(a) x op(b) for 2-D operands, op = transpose where asked; transposes are read in place.
Tensor matmul_2d(const Tensor& a, const Tensor& b, bool trans_a, bool trans_b);
// x [N, in] W [out, in] + bias [out] (bias may be undefined): PyTorch's Linear.
Tensor linear(const Tensor& x, const Tensor& weight, const Tensor& bias);
Tensor cross(const Tensor& a, const Tensor& b);  // along the last axis (size 3), same shapes

// ---- fused (ops_fused.cpp): fewer passes and tape nodes for per-row networks ----
// leaky_relu(linear(x, weight, bias)) for x [N, in], one pass over the product; slope >= 0.
Tensor linear_leaky_relu(const Tensor& x, const Tensor& weight, const Tensor& bias, float negative_slope);
// g * leaky_relu'(y) with the mask read from the activation's output y (slope >= 0 keeps signs).
Tensor leaky_relu_grad(const Tensor& g, const Tensor& y, float negative_slope);
// rows [N, G, F], weight [G, F] -> [N, G]: one dot product per group (a Linear(F -> 1) head per group).
Tensor group_dot(const Tensor& rows, const Tensor& weight);
// per_group [N, G], weight [G, F] -> [N, G, F] = per_group[n, g] weight[g, f] (group_dot's row gradient).
Tensor group_scale(const Tensor& per_group, const Tensor& weight);
// per_group [N, G], rows [N, G, F] -> [G, F] = sum_n per_group[n, g] rows[n, g, f] (group_dot's weight gradient).
Tensor group_dot_weight_grad(const Tensor& per_group, const Tensor& rows);

}  // namespace p2m::nn

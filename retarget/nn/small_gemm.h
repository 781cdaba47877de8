// Row-block products with a small right operand (internal to p2m_nn): y[n, m] = a[n, k] b[k, m] on the
// register-tiled conv kernels, reading a and b in place (no packing, no clearing of y).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "retarget/nn/layout.h"

namespace p2m::nn::detail {

// src [rows, cols] row-major written transposed into dst [cols, rows], in cache-sized blocks (split
// across the pool when large).
void transpose_into(const float* src, int64_t rows, int64_t cols, float* dst);
inline std::vector<float> transposed(const float* src, int64_t rows, int64_t cols) {
  std::vector<float> t(static_cast<std::size_t>(rows * cols));
  transpose_into(src, rows, cols, t.data());
  return t;
}

// Whether small_gemm serves these sizes: m a whole number of tiles (any depth k: a deep product is
// taken in panels of b that stay in cache).
bool small_gemm_fits(int64_t k, int64_t m);
// y = a b, all row-major; rows are split across the pool. Each element sums over k in order, whatever
// the thread count. Needs small_gemm_fits(k, m).
// With bf16 products on (precision.h) the product runs in bf16 (needs m a whole number of 32-float tiles).
void small_gemm(const float* a, int64_t n, int64_t k, const float* b, int64_t m, float* y);

// Bias and LeakyReLU applied to each finished tile while it is in cache: y = act(a b + bias).
struct BiasLeakyRelu {
  const float* bias;  // [m]
  float slope;
};
// Whether small_gemm_bf16 serves these sizes.
bool small_gemm_bf16_fits(int64_t k, int64_t m);
// small_gemm in bf16 (only where cpu_has_bf16()), with an optional bias + activation epilogue: the same
// values as the product followed by a separate pass, without a second pass over y.
void small_gemm_bf16(const float* a, int64_t n, int64_t k, const float* b, int64_t m, float* y, const BiasLeakyRelu* epilogue = nullptr);
// The same product with b given as its transpose w [m, k] (a Linear's weight), rounded and paired
// straight from w: the same values as small_gemm_bf16(a, n, k, transposed(w), m, ...).
void small_gemm_bf16_wt(const float* a, int64_t n, int64_t k, const float* w, int64_t m, float* y, const BiasLeakyRelu* epilogue = nullptr);

// Whether tall_gemm_tn serves a^T b for a [rows, n] and b [rows, m]: many rows reduced into a result
// with few rows (n <= 256) and a width m of whole vectors.
bool tall_gemm_tn_fits(int64_t rows, int64_t n, int64_t m);
// y[n, m] = a^T b (a weight gradient: x^T g over every row of a batch). Rows are cut into fixed chunks
// whose partial products are added in chunk order, so the result does not depend on the thread count.
// Needs tall_gemm_tn_fits(rows, n, m).
void tall_gemm_tn(const float* a, int64_t rows, int64_t n, const float* b, int64_t m, float* y);

}  // namespace p2m::nn::detail

// bfloat16 products on AVX-512 BF16 (internal to p2m_nn): fp32 inputs rounded to bf16 (nearest even)
// once per product, multiplied in pairs and accumulated in fp32 by vdpbf16ps. Call only where
// cpu_has_bf16() (precision.h): bf16_kernels.cpp alone is compiled for that instruction set, so the
// library still runs on CPUs without it.
#pragma once

#include <cstdint>

namespace p2m::nn::bf16 {

constexpr int kLanes = 16;          // fp32 outputs per vector
constexpr int kVecElems = 32;       // bf16 elements a vector reads: 16 pairs
using Bf16 = uint16_t;

// The bf16 of f, rounded to nearest even; subnormals become zeros of the same sign, as the vector
// conversion does.
Bf16 to_bf16(float f);

// dst[i] = to_bf16(src[i]) for i < n.
void convert(const float* src, int64_t n, Bf16* dst);
// Each of `groups` runs of k floats (src + g * src_stride) to ceil(k / 2) pairs: dst[g * dst_stride + i] =
// to_bf16(src[g * src_stride + i]) for i < k, a zero after an odd k.
void convert_groups(const float* src, int64_t groups, int k, int64_t src_stride, Bf16* dst, int64_t dst_stride);
// Pairs from two rows: dst[2 i] = to_bf16(a[i]), dst[2 i + 1] = to_bf16(b[i]) for i < n, where b holds nb
// (<= n) floats and is zero after them (b may be null: nb 0).
void interleave(const float* a, const float* b, int64_t n, int64_t nb, Bf16* dst);

// out[m * out_stride + v * kLanes + l] (+)= sum_p sum_e w[m * w_stride + p][e] * x[off[p] + at(v) + 2 l + e]
// for m < MR, v < NV, l < kLanes, p < n, e < 2, with w's pairs as one uint32 each (low half first) and x
// = base: the fp32 tile_gemm (conv_kernels.h) with the reduction taken two at a time.
using TileFn = void (*)(const uint32_t* w, int64_t w_stride, const Bf16* base, const int64_t* off, int n, float* out,
                        int64_t out_stride, int64_t v_stride, int64_t v_stride2);
constexpr int kMaxMR = 8;
TileFn tile_gemm_for(int mr, int nv, bool accumulate = false);  // mr 1..kMaxMR, nv 1, 2 or 4

// The accumulating tile_gemm with its vector v added at out + m * out_stride + (v % 2) * o_stride + (v / 2) *
// o_stride2 instead of at v * kLanes: a tile whose vectors belong to different rows of its destination
// (two batch elements, or one each) added there directly.
using IntoFn = void (*)(const uint32_t* w, int64_t w_stride, const Bf16* base, const int64_t* off, int n, float* out,
                        int64_t out_stride, int64_t v_stride, int64_t v_stride2, int64_t o_stride, int64_t o_stride2);
IntoFn tile_gemm_into_for(int mr, int nv);  // mr 1..kMaxMR, nv 1, 2 or 4

// The conv weight gradient with the taps in the lanes (conv_kernels.h tile_tap_dot) and output times
// taken two at a time: out[m * out_stride + c * k_taps + k] = sum_b sum_t g[b][m][t] * x_c[b](tap k at t)
// for m < MR, c < NC. g rows (bf16, zero after the last time, an even count) at g + b * g_batch + m * g_row,
// read as pairs (t, t + 1) for even t < 2 t_pairs. x rows at x + b * x_batch + off[c] are pair streams:
// element 2 i holds (position i, position i + 1). Not Halves: lane k reads the stream at 2 (t + k) (stride
// 1). Halves (stride 2): lanes 0..7 read the even phase's stream at 2 (t + j) (tap 2 j), lanes 8..15 the odd
// phase's, x_half elements further on (tap 2 j + 1).
using TapDotFn = void (*)(const Bf16* g, int64_t g_row, int64_t g_batch, const Bf16* x, const int64_t* off, int64_t x_batch,
                          int64_t x_half, int batch, int t_pairs, int k_taps, float* out, int64_t out_stride);
constexpr int kTapMR = 4, kTapNC = 6;
TapDotFn tile_tap_dot_for(int mr, int nc, bool halves);  // mr 1..kTapMR, nc 1..kTapNC

// out[i * ldo + v * kLanes + l] = sum_p sum_e a[p * lda + i][e] * b[p * ldb + v * kVecElems + 2 l + e] for i < MR,
// v < NV, p < pairs: small_gemm's tall_tile (a^T b over many rows) with the rows taken two at a time; a's
// pairs as one uint32 each, b's rows p as interleaved pairs of two rows.
using TallFn = void (*)(const uint32_t* a, int64_t lda, const Bf16* b, int64_t ldb, int64_t pairs, float* out, int64_t ldo);
constexpr int kTallMR = 6;
TallFn tall_tile_for(int mr, int nv);  // mr 1 or kTallMR, nv 1..4

}  // namespace p2m::nn::bf16

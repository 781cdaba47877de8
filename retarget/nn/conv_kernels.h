// Register-tiled micro-kernels of the block convolution (internal to p2m_nn). Written with GCC/Clang
// vector extensions, so they compile to AVX-512, AVX2 or SSE as the target allows.
#pragma once

#include <cstdint>
#include <cstring>

#include <immintrin.h>

namespace p2m::nn::kernels {

#if defined(__AVX512F__)
constexpr int kVL = 16;
#elif defined(__AVX__)
constexpr int kVL = 8;
#else
constexpr int kVL = 4;
#endif
typedef float VecF __attribute__((vector_size(kVL * sizeof(float))));

// Vector registers a tile may fill: 32 with AVX-512, 16 with AVX2 and SSE. A tile's accumulators, the
// vectors it loads per step and a broadcast must fit, or the compiler keeps accumulators in memory
// inside the inner loop: with the AVX-512 shapes (16-24 accumulators) an AVX2 core ran the dog layer
// at 41 % of its FMA peak. The tile shape never changes a sum's order, only which sums run together.
#if defined(__AVX512F__)
constexpr int kVectorRegisters = 32;
#else
constexpr int kVectorRegisters = 16;
#endif
constexpr bool kWideRegisterFile = kVectorRegisters >= 32;

inline VecF loadu(const float* p) {
  VecF v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void storeu(float* p, VecF v) { std::memcpy(p, &v, sizeof v); }
// kVL/2 floats from lo, then kVL/2 from hi (one load and one insert on AVX-512).
inline VecF load_halves(const float* lo, const float* hi) {
#if defined(__AVX512F__)
  __m512 v = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(lo)), _mm256_loadu_ps(hi), 1);
  VecF r;
  std::memcpy(&r, &v, sizeof r);
  return r;
#elif defined(__AVX__)
  // Intrinsics, not two memcpy into one vector: GCC built that as two 16-byte stores to the stack and a
  // 32-byte load back, which no store forwards, and it stalled each tap vector of the AVX2 kernels.
  __m256 v = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(lo)), _mm_loadu_ps(hi), 1);
  VecF r;
  std::memcpy(&r, &v, sizeof r);
  return r;
#else
  VecF r;
  std::memcpy(&r, lo, sizeof(float) * kVL / 2);
  std::memcpy(reinterpret_cast<char*>(&r) + sizeof(float) * kVL / 2, hi, sizeof(float) * kVL / 2);
  return r;
#endif
}

// *p in every lane, loaded straight into the vector (one load, no arithmetic port): `VecF{} + *p` became
// an add and a register broadcast, which took the FMA ports' slots and held the 16-register tiles at half
// of an AVX2 core's peak.
inline VecF splat(const float* p) {
#if defined(__AVX512F__)
  __m512 v = _mm512_set1_ps(*p);
#elif defined(__AVX__)
  __m256 v = _mm256_broadcast_ss(p);
#else
  __m128 v = _mm_load1_ps(p);
#endif
  VecF r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}

// Horizontal sum by halving (a fixed tree, so a fixed rounding order).
template <int N>
struct Lanes {
  typedef float type __attribute__((vector_size(N * sizeof(float))));
};
template <int N>
inline float hsum(typename Lanes<N>::type v) {
  if constexpr (N == 1) {
    return v[0];
  } else {
    typename Lanes<N / 2>::type lo, hi;
    std::memcpy(&lo, &v, sizeof lo);
    std::memcpy(&hi, reinterpret_cast<const char*>(&v) + sizeof lo, sizeof hi);
    return hsum<N / 2>(lo + hi);
  }
}

// out[m][v * kVL + l] = sum_r w[m * w_stride + r] * (base + off[r] + at(v))[l] for m < MR, v < NV,
// l < kVL: an MR x (NV * kVL) output tile held in registers while r runs over the whole reduction.
// at(v) = (v % 2) * v_stride + (v / 2) * v_stride2: with v_stride2 = 2 v_stride the vectors are
// evenly spaced. With v_stride = kVL they are one row read NV * kVL wide (the caller pads rows); a larger
// v_stride takes each vector from another place (the next batch element when rows are a single vector);
// v_stride = kVL and v_stride2 = the batch's stride take two vectors from each of two batch elements
// (rows of two vectors).
// With Accumulate the tile is added to what out holds (a product split over several depth panels).
template <int MR, int NV, bool Accumulate = false>
void tile_gemm(const float* w, int64_t w_stride, const float* base, const int64_t* off, int n, float* out, int64_t out_stride,
               int64_t v_stride, int64_t v_stride2) {
  int64_t at[NV];  // where vector v is read: (v % 2) * v_stride + (v / 2) * v_stride2
#pragma GCC unroll 4
  for (int v = 0; v < NV; ++v) at[v] = (v % 2) * v_stride + (v / 2) * v_stride2;
  VecF acc[MR][NV];
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) acc[m][v] = Accumulate ? loadu(out + m * out_stride + v * kVL) : VecF{};
  for (int r = 0; r < n; ++r) {
    const float* xr = base + off[r];
    VecF xv[NV];
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) xv[v] = loadu(xr + at[v]);
#pragma GCC unroll 8
    for (int m = 0; m < MR; ++m) {
      VecF wb = splat(w + m * w_stride + r);
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) acc[m][v] += wb * xv[v];
    }
  }
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) storeu(out + m * out_stride + v * kVL, acc[m][v]);
}

using TileFn = void (*)(const float*, int64_t, const float*, const int64_t*, int, float*, int64_t, int64_t, int64_t);
constexpr int kMaxMR = 8;
// The widest tile_gemm tile in vectors, and its rows for nv vectors: MR x NV accumulators + NV row
// vectors + 1 broadcast within the registers (AVX-512: 6 x 4, 29 of 32, or 8 x 2; 16 registers: 6 x 2 or
// 8 x 1). With 4 vectors, 6 rows instead of 4 load each row vector for more products: one iteration 95 ->
// 92.6 ms in fp32 (session 17); 12 x 2 (27 registers) was slower than 8 x 2.
constexpr int kMaxNV = kWideRegisterFile ? 4 : 2;
constexpr int gemm_rows(int nv) {
  if (kWideRegisterFile) return nv == 4 ? 6 : kMaxMR;
  return nv == 1 ? kMaxMR : 6;
}

// The tile kernel for mr rows (1..kMaxMR) and nv vectors (1, 2 or 4); with accumulate it adds to out.
TileFn tile_gemm_for(int mr, int nv, bool accumulate = false);

// out[m * out_stride + j] = sum_b sum_t g[b][m][t] * x[b][j][t] for m < MR, j < NR, t < tvecs * kVL:
// g rows at g + b * g_batch + m * g_row, x rows at x + b * x_batch + off[j]. g must be zero past the
// valid length (x may hold anything finite there). Sums run in a fixed order.
template <int MR, int NR>
void tile_dot(const float* g, int64_t g_row, int64_t g_batch, const float* x, const int64_t* off, int64_t x_batch,
              int batch, int tvecs, float* out, int64_t out_stride) {
  VecF acc[MR][NR];
#pragma GCC unroll 4
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 4
    for (int j = 0; j < NR; ++j) acc[m][j] = VecF{};
  for (int b = 0; b < batch; ++b) {
    const float* gb = g + b * g_batch;
    const float* xb = x + b * x_batch;
    for (int tv = 0; tv < tvecs; ++tv) {
      VecF gv[MR], xv[NR];
#pragma GCC unroll 4
      for (int m = 0; m < MR; ++m) gv[m] = loadu(gb + m * g_row + tv * kVL);
#pragma GCC unroll 4
      for (int j = 0; j < NR; ++j) xv[j] = loadu(xb + off[j] + tv * kVL);
#pragma GCC unroll 4
      for (int m = 0; m < MR; ++m)
#pragma GCC unroll 4
        for (int j = 0; j < NR; ++j) acc[m][j] += gv[m] * xv[j];
    }
  }
  for (int m = 0; m < MR; ++m)
    for (int j = 0; j < NR; ++j) out[m * out_stride + j] = hsum<kVL>(acc[m][j]);
}

using DotFn = void (*)(const float*, int64_t, int64_t, const float*, const int64_t*, int64_t, int, int, float*, int64_t);
// MR x NR accumulators + MR + NR loaded vectors: 4 x 4 (24 registers) with AVX-512, 3 x 3 (15) otherwise.
constexpr int kDotMR = kWideRegisterFile ? 4 : 3, kDotNR = kWideRegisterFile ? 4 : 3;
DotFn tile_dot_for(int mr, int nr);  // mr 1..kDotMR, nr 1..kDotNR

// Weight gradient with the taps in the vector lanes (K <= NT * kVL: NT tap vectors per row), so no
// horizontal sums: out[m * out_stride + c * K + k] = sum_b sum_t g[b][m][t] * (tap k of x row c of batch b
// at output t), g rows at g + b * g_batch + m * g_row, x rows at x + b * x_batch + off[c]. Every element
// sums over b, then t, ascending. Three ways to read a row's taps at t:
// - x_tstride 1, not Halves: the (stride-1) input itself, lane l of tap vector v = x[t + v * kVL + l]; a
//   row is read up to NT * kVL - K floats past its end, so the caller pads the buffer (those lanes are
//   dropped);
// - x_tstride NT * kVL, not Halves: an im2col copy with NT tap vectors per output position (any stride);
// - Halves (stride 2, K <= NT * kVL): the row split into its two stride phases, the second x_tstride
//   floats after the first; in tap vector v the low half of the lanes reads phase 0 at t + v * kVL / 2
//   (taps v * kVL + 0, 2, 4, ...), the high half phase 1 there (taps v * kVL + 1, 3, ...): the even and odd
//   taps without an im2col copy.
// K = 15 on AVX2 (kVL 8) is NT = 2: with one tap per lane of a dot over t instead (tile_dot), each
// output needed a horizontal sum, and the loads of overlapping, misaligned input rows outnumbered the FMAs.
template <int MR, int NC, bool Halves = false, int NT = 1>
void tile_tap_dot(const float* g, int64_t g_row, int64_t g_batch, const float* x, const int64_t* off, int64_t x_batch,
                  int64_t x_tstride, int batch, int t_out, int k_taps, float* out, int64_t out_stride) {
  constexpr int kHalf = kVL / 2;
  VecF acc[MR][NC][NT];
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c)
#pragma GCC unroll 2
      for (int v = 0; v < NT; ++v) acc[m][c][v] = VecF{};
  for (int b = 0; b < batch; ++b) {
    const float* gb = g + b * g_batch;
    const float* xr[NC];
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) xr[c] = x + b * x_batch + off[c];
    for (int t = 0; t < t_out; ++t) {
      VecF xv[NC][NT];
#pragma GCC unroll 8
      for (int c = 0; c < NC; ++c)
#pragma GCC unroll 2
        for (int v = 0; v < NT; ++v) {
          if constexpr (Halves) {
            xv[c][v] = load_halves(xr[c] + t + v * kHalf, xr[c] + x_tstride + t + v * kHalf);
          } else {
            xv[c][v] = loadu(xr[c] + t * x_tstride + v * kVL);
          }
        }
#pragma GCC unroll 8
      for (int m = 0; m < MR; ++m) {
        VecF gv = splat(gb + m * g_row + t);
#pragma GCC unroll 8
        for (int c = 0; c < NC; ++c)
#pragma GCC unroll 2
          for (int v = 0; v < NT; ++v) acc[m][c][v] += gv * xv[c][v];
      }
    }
  }
  // Unrolled, so every accumulator is named by constants and none has to live in memory (indexed at run
  // time here, GCC stored all of them to the stack on every step of the loop above).
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) {
      float lanes[NT * kVL];
#pragma GCC unroll 2
      for (int v = 0; v < NT; ++v) storeu(lanes + v * kVL, acc[m][c][v]);
      float* o = out + m * out_stride + c * k_taps;
      if constexpr (Halves) {
        for (int i = 0; i < NT * kVL; ++i) {
          const int v = i / kVL, l = i % kVL;
          const int k = v * kVL + (l < kHalf ? 2 * l : 2 * (l - kHalf) + 1);
          if (k < k_taps) o[k] = lanes[i];
        }
      } else {
        std::memcpy(o, lanes, sizeof(float) * k_taps);
      }
    }
}

using TapDotFn = void (*)(const float*, int64_t, int64_t, const float*, const int64_t*, int64_t, int64_t, int, int, int,
                          float*, int64_t);
// Tap vectors per row the weight gradient's taps-in-lanes kernels handle (K <= kMaxTapVectors * kVL).
constexpr int kMaxTapVectors = 2;
// Tile shapes: MR x NC x NT accumulators + NC x NT tap vectors + 1 broadcast within the registers. One tap
// vector: 4 x 6 (31 registers) with AVX-512, 3 x 3 (13) otherwise; two: 4 x 3 (31) with AVX-512, 6 x 1
// (15) otherwise.
constexpr int tap_rows(int nt) { return kWideRegisterFile ? 4 : (nt == 1 ? 3 : 6); }
constexpr int tap_columns(int nt) { return kWideRegisterFile ? (nt == 1 ? 6 : 3) : (nt == 1 ? 3 : 1); }
constexpr int kTapMR = tap_rows(1), kTapNC = tap_columns(1);
// mr 1..tap_rows(nt), nc 1..tap_columns(nt), nt 1..kMaxTapVectors.
TapDotFn tile_tap_dot_for(int mr, int nc, bool halves = false, int nt = 1);

}  // namespace p2m::nn::kernels

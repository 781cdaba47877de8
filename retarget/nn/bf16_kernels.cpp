// The AVX-512 BF16 kernels. This file alone is compiled with -mavx512bf16 (CMakeLists.txt); it uses no
// inline function of another header that another file could share, so none of its code is reached
// except through these functions, which run only where the CPU has the instructions.
#include "retarget/nn/bf16_kernels.h"

#include <immintrin.h>

#include <cstring>
#include <utility>

namespace p2m::nn::bf16 {
namespace {

// Pairs from two vectors: (a0, b0, a1, b1, ...). cvtne2ps puts b's 16 values in the high half.
inline __m512i pack_pairs(__m512 a, __m512 b) {
  const __m512i idx = _mm512_set_epi16(31, 15, 30, 14, 29, 13, 28, 12, 27, 11, 26, 10, 25, 9, 24, 8, 23, 7, 22, 6, 21, 5,
                                       20, 4, 19, 3, 18, 2, 17, 1, 16, 0);
  return _mm512_permutexvar_epi16(idx, (__m512i)_mm512_cvtne2ps_pbh(b, a));
}

inline __mmask16 first(int64_t n) { return n >= 16 ? __mmask16(0xffff) : __mmask16((1u << n) - 1u); }

// The tile's vector v is read at (v % 2) v_stride + (v / 2) v_stride2 and written at (v % 2) o_stride +
// (v / 2) o_stride2 of its row.
template <int MR, int NV, bool Accumulate>
inline void tile_gemm_impl(const uint32_t* w, int64_t w_stride, const Bf16* base, const int64_t* off, int n, float* out,
                           int64_t out_stride, int64_t v_stride, int64_t v_stride2, int64_t o_stride, int64_t o_stride2) {
  int64_t at[NV], to[NV];
#pragma GCC unroll 4
  for (int v = 0; v < NV; ++v) {
    at[v] = (v % 2) * v_stride + (v / 2) * v_stride2;
    to[v] = (v % 2) * o_stride + (v / 2) * o_stride2;
  }
  __m512 acc[MR][NV];
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) acc[m][v] = Accumulate ? _mm512_loadu_ps(out + m * out_stride + to[v]) : _mm512_setzero_ps();
  for (int p = 0; p < n; ++p) {
    const Bf16* xr = base + off[p];
    __m512bh xv[NV];
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) xv[v] = (__m512bh)_mm512_loadu_si512(xr + at[v]);
#pragma GCC unroll 8
    for (int m = 0; m < MR; ++m) {
      const __m512bh wb = (__m512bh)_mm512_set1_epi32(static_cast<int>(w[m * w_stride + p]));
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) acc[m][v] = _mm512_dpbf16_ps(acc[m][v], wb, xv[v]);
    }
  }
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) _mm512_storeu_ps(out + m * out_stride + to[v], acc[m][v]);
}

template <int MR, int NV, bool Accumulate>
void tile_gemm(const uint32_t* w, int64_t w_stride, const Bf16* base, const int64_t* off, int n, float* out, int64_t out_stride,
               int64_t v_stride, int64_t v_stride2) {
  tile_gemm_impl<MR, NV, Accumulate>(w, w_stride, base, off, n, out, out_stride, v_stride, v_stride2, kLanes, 2 * kLanes);
}

template <int MR, int NV>
void tile_gemm_into(const uint32_t* w, int64_t w_stride, const Bf16* base, const int64_t* off, int n, float* out,
                    int64_t out_stride, int64_t v_stride, int64_t v_stride2, int64_t o_stride, int64_t o_stride2) {
  tile_gemm_impl<MR, NV, true>(w, w_stride, base, off, n, out, out_stride, v_stride, v_stride2, o_stride, o_stride2);
}

template <int NV, int... MR>
IntoFn pick_into(int mr, std::integer_sequence<int, MR...>) {
  IntoFn fns[] = {&tile_gemm_into<MR + 1, NV>...};
  return fns[mr - 1];
}

template <int NV, bool Acc, int... MR>
TileFn pick(int mr, std::integer_sequence<int, MR...>) {
  TileFn fns[] = {&tile_gemm<MR + 1, NV, Acc>...};
  return fns[mr - 1];
}
template <bool Acc>
TileFn pick_gemm(int mr, int nv) {
  auto seq = std::make_integer_sequence<int, kMaxMR>{};
  switch (nv) {
    case 1: return pick<1, Acc>(mr, seq);
    case 2: return pick<2, Acc>(mr, seq);
    default: return pick<4, Acc>(mr, seq);
  }
}

template <int MR, int NC, bool Halves>
void tile_tap_dot(const Bf16* g, int64_t g_row, int64_t g_batch, const Bf16* x, const int64_t* off, int64_t x_batch,
                  int64_t x_half, int batch, int t_pairs, int k_taps, float* out, int64_t out_stride) {
  __m512 acc[MR][NC];
#pragma GCC unroll 4
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) acc[m][c] = _mm512_setzero_ps();
  for (int b = 0; b < batch; ++b) {
    const Bf16* gb = g + b * g_batch;
    const Bf16* xr[NC];
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) xr[c] = x + b * x_batch + off[c];
    for (int tp = 0; tp < t_pairs; ++tp) {
      const int t = 2 * tp;
      __m512bh xv[NC];
#pragma GCC unroll 8
      for (int c = 0; c < NC; ++c) {
        if constexpr (Halves) {
          xv[c] = (__m512bh)_mm512_inserti64x4(_mm512_castsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(xr[c] + 2 * t))),
                                               _mm256_loadu_si256(reinterpret_cast<const __m256i*>(xr[c] + x_half + 2 * t)), 1);
        } else {
          xv[c] = (__m512bh)_mm512_loadu_si512(xr[c] + 2 * t);
        }
      }
#pragma GCC unroll 4
      for (int m = 0; m < MR; ++m) {
        uint32_t pair;
        std::memcpy(&pair, gb + m * g_row + t, sizeof pair);
        const __m512bh gv = (__m512bh)_mm512_set1_epi32(static_cast<int>(pair));
#pragma GCC unroll 8
        for (int c = 0; c < NC; ++c) acc[m][c] = _mm512_dpbf16_ps(acc[m][c], gv, xv[c]);
      }
    }
  }
  for (int m = 0; m < MR; ++m)
    for (int c = 0; c < NC; ++c) {
      alignas(64) float lanes[kLanes];
      _mm512_store_ps(lanes, acc[m][c]);
      float* o = out + m * out_stride + c * k_taps;
      for (int l = 0; l < kLanes; ++l) {
        const int k = Halves ? (l < kLanes / 2 ? 2 * l : 2 * (l - kLanes / 2) + 1) : l;
        if (k < k_taps) o[k] = lanes[l];
      }
    }
}

template <int MR, bool Halves, int... NC>
TapDotFn pick_tap(int nc, std::integer_sequence<int, NC...>) {
  TapDotFn fns[] = {&tile_tap_dot<MR, NC + 1, Halves>...};
  return fns[nc - 1];
}
template <bool Halves>
TapDotFn pick_tap_rows(int mr, int nc) {
  auto seq = std::make_integer_sequence<int, kTapNC>{};
  switch (mr) {
    case 1: return pick_tap<1, Halves>(nc, seq);
    case 2: return pick_tap<2, Halves>(nc, seq);
    case 3: return pick_tap<3, Halves>(nc, seq);
    default: return pick_tap<4, Halves>(nc, seq);
  }
}

template <int MR, int NV>
void tall_tile(const uint32_t* a, int64_t lda, const Bf16* b, int64_t ldb, int64_t pairs, float* out, int64_t ldo) {
  __m512 acc[MR][NV];
  for (int i = 0; i < MR; ++i)
    for (int v = 0; v < NV; ++v) acc[i][v] = _mm512_setzero_ps();
  for (int64_t p = 0; p < pairs; ++p) {
    __m512bh bv[NV];
    for (int v = 0; v < NV; ++v) bv[v] = (__m512bh)_mm512_loadu_si512(b + p * ldb + v * kVecElems);
    for (int i = 0; i < MR; ++i) {
      const __m512bh ab = (__m512bh)_mm512_set1_epi32(static_cast<int>(a[p * lda + i]));
      for (int v = 0; v < NV; ++v) acc[i][v] = _mm512_dpbf16_ps(acc[i][v], ab, bv[v]);
    }
  }
  for (int i = 0; i < MR; ++i)
    for (int v = 0; v < NV; ++v) _mm512_storeu_ps(out + i * ldo + v * kLanes, acc[i][v]);
}

template <int MR>
TallFn pick_tall(int nv) {
  switch (nv) {
    case 1: return &tall_tile<MR, 1>;
    case 2: return &tall_tile<MR, 2>;
    case 3: return &tall_tile<MR, 3>;
    default: return &tall_tile<MR, 4>;
  }
}

}  // namespace

TallFn tall_tile_for(int mr, int nv) { return mr == 1 ? pick_tall<1>(nv) : pick_tall<kTallMR>(nv); }

TapDotFn tile_tap_dot_for(int mr, int nc, bool halves) { return halves ? pick_tap_rows<true>(mr, nc) : pick_tap_rows<false>(mr, nc); }

Bf16 to_bf16(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  if ((u & 0x7f800000u) == 0) return static_cast<Bf16>((u >> 16) & 0x8000u);  // zero or subnormal
  u += 0x7fffu + ((u >> 16) & 1u);
  return static_cast<Bf16>(u >> 16);
}

void convert(const float* src, int64_t n, Bf16* dst) {
  int64_t i = 0;
  for (; i + 16 <= n; i += 16) _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + i), (__m256i)_mm512_cvtneps_pbh(_mm512_loadu_ps(src + i)));
  if (i < n) {
    const __mmask16 k = first(n - i);
    _mm256_mask_storeu_epi16(dst + i, k, (__m256i)_mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(k, src + i)));
  }
}

void convert_groups(const float* src, int64_t groups, int k, int64_t src_stride, Bf16* dst, int64_t dst_stride) {
  const int padded = (k + 1) / 2 * 2;
  for (int64_t g = 0; g < groups; ++g) {
    const float* s = src + g * src_stride;
    Bf16* d = dst + g * dst_stride;
    int i = 0;
    for (; i + 16 <= k; i += 16) _mm256_storeu_si256(reinterpret_cast<__m256i*>(d + i), (__m256i)_mm512_cvtneps_pbh(_mm512_loadu_ps(s + i)));
    if (i < padded) {
      // The masked load leaves zeros past k; the store writes up to the pair's end.
      const __m512 v = _mm512_maskz_loadu_ps(first(k - i), s + i);
      _mm256_mask_storeu_epi16(d + i, first(padded - i), (__m256i)_mm512_cvtneps_pbh(v));
    }
  }
}

void interleave(const float* a, const float* b, int64_t n, int64_t nb, Bf16* dst) {
  int64_t i = 0;
  for (; i + 16 <= nb; i += 16) _mm512_storeu_si512(dst + 2 * i, pack_pairs(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i)));
  for (; i < n; i += 16) {
    const int64_t left = n - i, left_b = nb > i ? nb - i : 0;
    const __m512 va = _mm512_maskz_loadu_ps(first(left), a + i);
    const __m512 vb = left_b > 0 ? _mm512_maskz_loadu_ps(first(left_b), b + i) : _mm512_setzero_ps();
    const __m512i p = pack_pairs(va, vb);
    const int64_t elems = 2 * (left < 16 ? left : 16);
    _mm512_mask_storeu_epi16(dst + 2 * i, elems >= 32 ? __mmask32(0xffffffffu) : __mmask32((1u << elems) - 1u), p);
  }
}

IntoFn tile_gemm_into_for(int mr, int nv) {
  auto seq = std::make_integer_sequence<int, kMaxMR>{};
  switch (nv) {
    case 1: return pick_into<1>(mr, seq);
    case 2: return pick_into<2>(mr, seq);
    default: return pick_into<4>(mr, seq);
  }
}

TileFn tile_gemm_for(int mr, int nv, bool accumulate) {
  return accumulate ? pick_gemm<true>(mr, nv) : pick_gemm<false>(mr, nv);
}

}  // namespace p2m::nn::bf16

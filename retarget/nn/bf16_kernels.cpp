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

template <int MR, int NV, bool Accumulate>
void tile_gemm(const uint32_t* w, int64_t w_stride, const Bf16* base, const int64_t* off, int n, float* out, int64_t out_stride,
               int64_t v_stride) {
  __m512 acc[MR][NV];
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) acc[m][v] = Accumulate ? _mm512_loadu_ps(out + m * out_stride + v * kLanes) : _mm512_setzero_ps();
  for (int p = 0; p < n; ++p) {
    const Bf16* xr = base + off[p];
    __m512bh xv[NV];
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) xv[v] = (__m512bh)_mm512_loadu_si512(xr + v * v_stride);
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
    for (int v = 0; v < NV; ++v) _mm512_storeu_ps(out + m * out_stride + v * kLanes, acc[m][v]);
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

}  // namespace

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

TileFn tile_gemm_for(int mr, int nv, bool accumulate) {
  return accumulate ? pick_gemm<true>(mr, nv) : pick_gemm<false>(mr, nv);
}

}  // namespace p2m::nn::bf16

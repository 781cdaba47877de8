// Products of many rows with a small matrix (the per-row networks' layers): each block of rows times
// all of b on the conv tile kernels, with b's rows as the kernel's input rows and a's entries broadcast.
#include "retarget/nn/small_gemm.h"

#include <algorithm>
#include <vector>

#include "retarget/nn/conv_kernels.h"
#include "retarget/nn/parallel.h"

namespace p2m::nn::detail {
namespace {

// One column panel of b (k x tile floats) stays in L1/L2 while a thread's row blocks stream past it.
constexpr int64_t kMaxDepth = 256;

int vectors_for(int64_t m) { return m % (4 * kernels::kVL) == 0 ? 4 : 2; }

}  // namespace

bool small_gemm_fits(int64_t k, int64_t m) { return k >= 1 && m % (2 * kernels::kVL) == 0; }

void small_gemm(const float* a, int64_t n, int64_t k, const float* b, int64_t m, float* y) {
  const int nv = vectors_for(m);
  const int mr = nv == 4 ? 4 : kernels::kMaxMR;
  const int64_t tile = int64_t(nv) * kernels::kVL;
  const int64_t depth = std::min(k, kMaxDepth);
  std::vector<int64_t> off(depth);
  for (int64_t r = 0; r < depth; ++r) off[r] = r * m;
  const int64_t blocks = (n + mr - 1) / mr;
  parallel_for(blocks, [&](int64_t s, int64_t e) {
    // Panels outside: each (depth x tile) panel of b is read from cache by every row block. A deep k is
    // split into panels of kMaxDepth whose products are added in order (so sums keep a fixed order).
    for (int64_t c0 = 0; c0 < m; c0 += tile)
      for (int64_t k0 = 0; k0 < k; k0 += kMaxDepth) {
        const int kc = static_cast<int>(std::min(kMaxDepth, k - k0));
        for (int64_t blk = s; blk < e; ++blk) {
          const int64_t r0 = blk * mr;
          const int rows = static_cast<int>(std::min<int64_t>(mr, n - r0));
          kernels::tile_gemm_for(rows, nv, k0 > 0)(a + r0 * k + k0, k, b + k0 * m + c0, off.data(), kc, y + r0 * m + c0, m,
                                                  kernels::kVL);
        }
      }
  }, std::max<int64_t>(1, (int64_t(1) << 16) / (mr * std::min(k, kMaxDepth) * m)));
}

namespace {

constexpr int64_t kTallChunk = 2048;  // rows per partial product: a chunk of b (<= 512 KiB) stays in L2
constexpr int kTallMR = 6;  // 6 x 4 accumulators + 4 row vectors + 1 broadcast fit the 32 AVX-512 registers

// out[i][j] (+)= sum_r a[r * lda + i] b[r * ldb + j] for i < MR, j < NV * kVL, r < rows: the result tile in
// registers, one row of b loaded per r and MR entries of a's row broadcast against it.
template <int MR, int NV>
void tall_tile(const float* a, int64_t lda, const float* b, int64_t ldb, int64_t rows, float* out, int64_t ldo) {
  using kernels::VecF;
  VecF acc[MR][NV];
  for (int i = 0; i < MR; ++i)
    for (int v = 0; v < NV; ++v) acc[i][v] = VecF{};
  for (int64_t r = 0; r < rows; ++r) {
    VecF bv[NV];
    for (int v = 0; v < NV; ++v) bv[v] = kernels::loadu(b + r * ldb + v * kernels::kVL);
    for (int i = 0; i < MR; ++i) {
      const VecF ab = VecF{} + a[r * lda + i];
      for (int v = 0; v < NV; ++v) acc[i][v] += ab * bv[v];
    }
  }
  for (int i = 0; i < MR; ++i)
    for (int v = 0; v < NV; ++v) kernels::storeu(out + i * ldo + v * kernels::kVL, acc[i][v]);
}

// One column panel (NV vectors wide, starting at column c0) of one chunk's a^T b, into out (ldo = m).
template <int NV>
void tall_panel(const float* a, int64_t n, const float* b, int64_t m, int64_t rows, float* out) {
  int64_t i = 0;
  for (; i + kTallMR <= n; i += kTallMR) tall_tile<kTallMR, NV>(a + i, n, b, m, rows, out + i * m, m);
  for (; i < n; ++i) tall_tile<1, NV>(a + i, n, b, m, rows, out + i * m, m);
}

}  // namespace

bool tall_gemm_tn_fits(int64_t rows, int64_t n, int64_t m) {
  return rows >= 1024 && n >= 1 && n <= 256 && m % kernels::kVL == 0 && m >= kernels::kVL;
}

void tall_gemm_tn(const float* a, int64_t rows, int64_t n, const float* b, int64_t m, float* y) {
  constexpr int64_t panel = 4 * kernels::kVL;
  const int64_t chunks = (rows + kTallChunk - 1) / kTallChunk, panels = (m + panel - 1) / panel;
  // One chunk writes the result directly; several write partial products, added below.
  std::vector<float> partial(chunks > 1 ? size_t(chunks) * n * m : 0);
  float* const sums = chunks > 1 ? partial.data() : y;
  // Work items are (chunk, column panel) pairs: enough of them for every thread even with one chunk.
  parallel_for(chunks * panels, [&](int64_t s, int64_t e) {
    for (int64_t item = s; item < e; ++item) {
      const int64_t c = item / panels, c0 = (item % panels) * panel;
      const int64_t r0 = c * kTallChunk, len = std::min(kTallChunk, rows - r0);
      float* out = sums + size_t(c) * n * m + c0;
      const float* ac = a + r0 * n;
      const float* bc = b + r0 * m + c0;
      switch (std::min<int64_t>(4, (m - c0) / kernels::kVL)) {
        case 1: tall_panel<1>(ac, n, bc, m, len, out); break;
        case 2: tall_panel<2>(ac, n, bc, m, len, out); break;
        case 3: tall_panel<3>(ac, n, bc, m, len, out); break;
        default: tall_panel<4>(ac, n, bc, m, len, out); break;
      }
    }
  });
  if (chunks == 1) return;
  // Chunks added in order: element k's sum is the same whichever thread computed which chunk.
  parallel_for(n * m, [&](int64_t s, int64_t e) {
    for (int64_t k = s; k < e; ++k) {
      float v = partial[k];
      for (int64_t c = 1; c < chunks; ++c) v += partial[size_t(c) * n * m + k];
      y[k] = v;
    }
  }, 256);
}

}  // namespace p2m::nn::detail

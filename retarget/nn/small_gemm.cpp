// Products of many rows with a small matrix (the per-row networks' layers): each block of rows times
// all of b on the conv tile kernels, with b's rows as the kernel's input rows and a's entries broadcast.
#include "retarget/nn/small_gemm.h"

#include <algorithm>
#include <vector>

#include "retarget/nn/bf16_kernels.h"
#include "retarget/nn/conv_kernels.h"
#include "retarget/nn/layout.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/precision.h"
#include "retarget/nn/thread_buffer.h"

namespace p2m::nn::detail {
namespace {

// One column panel of b (k x tile floats) stays in L1/L2 while a thread's row blocks stream past it.
constexpr int64_t kMaxDepth = 256;

int vectors_for(int64_t m) { return kernels::kMaxNV >= 4 && m % (4 * kernels::kVL) == 0 ? 4 : 2; }

}  // namespace

bool small_gemm_fits(int64_t k, int64_t m) { return k >= 1 && m % (2 * kernels::kVL) == 0; }

// Blocks of kTransposeBlock x kTransposeBlock: one block's source rows and destination rows stay in L1,
// where an element-by-element transpose of a wide matrix touches a new cache line per store (measured:
// ~3 % of a bf16 training iteration, serial, for the critics' weights).
void transpose_into(const float* src, int64_t rows, int64_t cols, float* dst) {
  constexpr int64_t kTransposeBlock = 32;
  const auto src_at = Layout<2>::row_major("transpose_into source [rows, cols]", rows, cols);
  const auto dst_at = Layout<2>::row_major("transpose_into destination [cols, rows]", cols, rows);
  const int64_t row_blocks = (rows + kTransposeBlock - 1) / kTransposeBlock;
  auto blocks = [&](int64_t b0, int64_t b1) {
    for (int64_t rb = b0; rb < b1; ++rb) {
      const int64_t r0 = rb * kTransposeBlock, r1 = std::min(rows, r0 + kTransposeBlock);
      for (int64_t c0 = 0; c0 < cols; c0 += kTransposeBlock) {
        const int64_t c1 = std::min(cols, c0 + kTransposeBlock);
        for (int64_t c = c0; c < c1; ++c)
          for (int64_t r = r0; r < r1; ++r) dst[dst_at.at(c, r)] = src[src_at.at(r, c)];
      }
    }
  };
  if (rows * cols >= (int64_t(1) << 16)) parallel_for(row_blocks, blocks, 1);
  else blocks(0, row_blocks);
}

bool small_gemm_bf16_fits(int64_t k, int64_t m) { return k >= 1 && m % (2 * bf16::kLanes) == 0; }

namespace {

// b's rows 2 p and 2 p + 1 interleaved into pair row p of b2 ([pair, (j, 2)]; a zero row after an odd k).
void pack_pairs(const float* b, int64_t k, int64_t m, bf16::Bf16* b2) {
  const int64_t k2 = (k + 1) / 2;
  const auto b_at = Layout<2>::row_major("small_gemm bf16 b [pair, (j, 2)]", k2, 2 * m);
  parallel_for(k2, [&](int64_t p0, int64_t p1) {
    for (int64_t p = p0; p < p1; ++p)
      bf16::interleave(b + 2 * p * m, 2 * p + 1 < k ? b + (2 * p + 1) * m : nullptr, m, 2 * p + 1 < k ? m : 0,
                       b2 + b_at.row({p, 0}, 2 * m));
  }, std::max<int64_t>(1, 16384 / m));
}

// The same pairs from b^T given as w [m, k] (a Linear's weight): w's row j rounded to bf16 holds, as one
// uint32 per pair, the pairs (p, j) for every p; written to b2 sixteen rows of w at a time, so that each
// pair row of b2 gets a whole cache line per block.
void pack_pairs_transposed(const float* w, int64_t m, int64_t k, bf16::Bf16* b2) {
  constexpr int64_t kRows = 16;
  const int64_t k2 = (k + 1) / 2;
  const auto w_at = Layout<2>::row_major("small_gemm weight [m, k]", m, k);
  const auto pairs_at = Layout<2>::row_major("small_gemm bf16 weight rows [row of the block, pair]", kRows, k2);
  const auto b2_at = Layout<2>::row_major("small_gemm bf16 b as pairs [pair, j]", k2, m);
  uint32_t* out = reinterpret_cast<uint32_t*>(b2);
  parallel_for((m + kRows - 1) / kRows, [&](int64_t q0, int64_t q1) {
    uint32_t* rows = reinterpret_cast<uint32_t*>(thread_buffer(ThreadBuffer::kBf16WeightRows, pairs_at.size()));
    for (int64_t q = q0; q < q1; ++q) {
      const int64_t j0 = q * kRows, count = std::min(kRows, m - j0);
      bf16::convert_groups(w + w_at.row({j0, 0}, k), count, static_cast<int>(k), k, reinterpret_cast<bf16::Bf16*>(rows), 2 * k2);
      for (int64_t p = 0; p < k2; ++p)
        for (int64_t r = 0; r < count; ++r) out[b2_at.at(p, j0 + r)] = rows[pairs_at.at(r, p)];
    }
  }, std::max<int64_t>(1, 4096 / (kRows * k2)));
}

// The bf16 product on b2 (pair rows of b): a's rows rounded to bf16 (k padded to even: its pairs are
// neighbours), and the same panels and tiles as the fp32 product (6 x 4 vectors, or 8 x 2).
void small_gemm_bf16_packed(const float* a, int64_t n, int64_t k, const bf16::Bf16* b2, int64_t m, float* y,
                            const BiasLeakyRelu* epilogue) {
  const int64_t lanes = bf16::kLanes;
  const int nv = m % (4 * lanes) == 0 ? 4 : 2;
  const int mr = nv == 4 ? 6 : bf16::kMaxMR;
  const int64_t tile = nv * lanes;
  const int64_t k2 = (k + 1) / 2;            // pairs
  const int64_t max_pairs = kMaxDepth / 2;  // per depth panel
  const auto a_at = Layout<2>::row_major("small_gemm bf16 a [n, pair]", n, k2);
  const auto b_at = Layout<2>::row_major("small_gemm bf16 b [pair, (j, 2)]", k2, 2 * m);
  const auto y_at = Layout<2>::row_major("small_gemm y [n, m]", n, m);
  uint32_t* a2 = reinterpret_cast<uint32_t*>(thread_buffer(ThreadBuffer::kBf16Weights, a_at.size()));
  parallel_for(n, [&](int64_t r0, int64_t r1) {
    bf16::convert_groups(a + r0 * k, r1 - r0, static_cast<int>(k), k, reinterpret_cast<bf16::Bf16*>(a2 + a_at.at(r0, 0)), 2 * k2);
  }, std::max<int64_t>(1, 8192 / k));
  const int64_t depth = std::min(k2, max_pairs);
  std::vector<int64_t> off(depth);
  for (int64_t r = 0; r < depth; ++r) off[r] = b_at.at(r, 0);
  const int64_t blocks = (n + mr - 1) / mr;
  parallel_for(blocks, [&](int64_t s, int64_t e) {
    for (int64_t c0 = 0; c0 < m; c0 += tile)
      for (int64_t p0 = 0; p0 < k2; p0 += max_pairs) {
        const int kc = static_cast<int>(std::min(max_pairs, k2 - p0));
        for (int64_t blk = s; blk < e; ++blk) {
          const int64_t r0 = blk * mr;
          const int rows = static_cast<int>(std::min<int64_t>(mr, n - r0));
          float* yt = y + y_at.block({r0, c0}, {rows, tile});
          bf16::tile_gemm_for(rows, nv, p0 > 0)(a2 + a_at.block({r0, p0}, {rows, kc}), a_at.stride(0),
                                               b2 + b_at.block({p0, 2 * c0}, {kc, 2 * tile}), off.data(), kc, yt, y_at.stride(0),
                                               2 * lanes, 4 * lanes);
          if (epilogue && p0 + kc == k2) {
            const float* bias = epilogue->bias + c0;
            const float slope = epilogue->slope;
            for (int r = 0; r < rows; ++r) {
              float* yr = yt + r * y_at.stride(0);
              for (int64_t j = 0; j < tile; ++j) {
                const float v = yr[j] + bias[j];
                yr[j] = std::max(v, 0.0f) + slope * std::min(v, 0.0f);
              }
            }
          }
        }
      }
  }, std::max<int64_t>(1, (int64_t(1) << 16) / (mr * std::min(k, kMaxDepth) * m)));
}

bf16::Bf16* pairs_buffer(int64_t k, int64_t m) {
  return reinterpret_cast<bf16::Bf16*>(thread_buffer(ThreadBuffer::kBf16Input, size_t((k + 1) / 2 * m)));
}

}  // namespace

void small_gemm_bf16(const float* a, int64_t n, int64_t k, const float* b, int64_t m, float* y, const BiasLeakyRelu* epilogue) {
  bf16::Bf16* b2 = pairs_buffer(k, m);
  pack_pairs(b, k, m, b2);
  small_gemm_bf16_packed(a, n, k, b2, m, y, epilogue);
}

void small_gemm_bf16_wt(const float* a, int64_t n, int64_t k, const float* w, int64_t m, float* y, const BiasLeakyRelu* epilogue) {
  bf16::Bf16* b2 = pairs_buffer(k, m);
  pack_pairs_transposed(w, m, k, b2);
  small_gemm_bf16_packed(a, n, k, b2, m, y, epilogue);
}

void small_gemm(const float* a, int64_t n, int64_t k, const float* b, int64_t m, float* y) {
  if (bf16_products() && small_gemm_bf16_fits(k, m)) return small_gemm_bf16(a, n, k, b, m, y);
  const int nv = vectors_for(m);
  const int mr = kernels::gemm_rows(nv);
  const int64_t tile = int64_t(nv) * kernels::kVL;
  const int64_t depth = std::min(k, kMaxDepth);
  const auto a_at = Layout<2>::row_major("small_gemm a [n, k]", n, k);
  const auto b_at = Layout<2>::row_major("small_gemm b [k, m]", k, m);
  const auto y_at = Layout<2>::row_major("small_gemm y [n, m]", n, m);
  // The kernel's input rows: the rows of b in one depth panel, from the panel's first.
  std::vector<int64_t> off(depth);
  for (int64_t r = 0; r < depth; ++r) off[r] = b_at.at(r, 0);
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
          kernels::tile_gemm_for(rows, nv, k0 > 0)(a + a_at.block({r0, k0}, {rows, kc}), a_at.stride(0),
                                                  b + b_at.block({k0, c0}, {kc, tile}), off.data(), kc,
                                                  y + y_at.block({r0, c0}, {rows, tile}), y_at.stride(0), kernels::kVL,
                                                  2 * kernels::kVL);
        }
      }
  }, std::max<int64_t>(1, (int64_t(1) << 16) / (mr * std::min(k, kMaxDepth) * m)));
}

namespace {

// Rows per partial product. AVX-512: a chunk of b (<= 512 KiB) stays in L2. With 16 registers the
// panels are half as wide and a chunk's panel of b (512 rows x 2 vectors, 32 KiB) is re-read from L1 by
// every row tile of a (measured: 3 % of a training iteration on an AVX2 core against 2048 rows).
constexpr int64_t kTallChunk = kernels::kWideRegisterFile ? 2048 : 512;
// 6 x kMaxNV accumulators + kMaxNV row vectors + 1 broadcast: 29 of the 32 AVX-512 registers (panels of
// 4 vectors), 15 of 16 elsewhere (panels of 2).
constexpr int kTallMR = 6;
constexpr int64_t kTallPanel = kernels::kMaxNV * kernels::kVL;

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
      const VecF ab = kernels::splat(a + r * lda + i);
      for (int v = 0; v < NV; ++v) acc[i][v] += ab * bv[v];
    }
  }
  for (int i = 0; i < MR; ++i)
    for (int v = 0; v < NV; ++v) kernels::storeu(out + i * ldo + v * kernels::kVL, acc[i][v]);
}

// One column panel (NV vectors wide) of one chunk's a^T b: a is the chunk [rows, n], b and out start at
// the panel's first column of rows m floats long.
template <int NV>
void tall_panel(const float* a, int64_t n, const float* b, int64_t m, int64_t rows, float* out) {
  constexpr int64_t width = NV * kernels::kVL;
  const auto a_at = Layout<2>::row_major("tall_gemm_tn chunk of a [row, i]", rows, n);
  const auto b_at = Layout<2>::strided("tall_gemm_tn panel of b [row, j]", {rows, width}, {m, 1});
  const auto out_at = Layout<2>::strided("tall_gemm_tn panel of the result [i, j]", {n, width}, {m, 1});
  const float* panel = b + b_at.block({0, 0}, {rows, width});
  int64_t i = 0;
  for (; i + kTallMR <= n; i += kTallMR)
    tall_tile<kTallMR, NV>(a + a_at.block({0, i}, {rows, kTallMR}), a_at.stride(0), panel, b_at.stride(0), rows,
                           out + out_at.block({i, 0}, {kTallMR, width}), out_at.stride(0));
  for (; i < n; ++i)
    tall_tile<1, NV>(a + a_at.block({0, i}, {rows, 1}), a_at.stride(0), panel, b_at.stride(0), rows,
                     out + out_at.block({i, 0}, {1, width}), out_at.stride(0));
}

}  // namespace

bool tall_gemm_tn_fits(int64_t rows, int64_t n, int64_t m) {
  return rows >= 1024 && n >= 1 && n <= 256 && m % kernels::kVL == 0 && m >= kernels::kVL;
}

// The bf16 a^T b: rows 2 p and 2 p + 1 of a and of b interleaved into pair row p once (a zero row after an
// odd count), then the same chunks, panels and order of partial sums as the fp32 product.
static void tall_gemm_tn_bf16(const float* a, int64_t rows, int64_t n, const float* b, int64_t m, float* y) {
  using bf16::Bf16;
  constexpr int64_t lanes = bf16::kLanes, panel = 4 * lanes, chunk_pairs = kTallChunk / 2;
  const int64_t pairs = (rows + 1) / 2;
  const int64_t chunks = (pairs + chunk_pairs - 1) / chunk_pairs, panels = (m + panel - 1) / panel;
  const auto a_at = Layout<2>::row_major("tall_gemm_tn a [row, i]", rows, n);
  const auto b_at = Layout<2>::row_major("tall_gemm_tn b [row, j]", rows, m);
  const auto a2_at = Layout<2>::row_major("tall_gemm_tn bf16 a [pair, i]", pairs, n);
  const auto b2_at = Layout<2>::row_major("tall_gemm_tn bf16 b [pair, (j, 2)]", pairs, 2 * m);
  uint32_t* a2 = reinterpret_cast<uint32_t*>(thread_buffer(ThreadBuffer::kBf16Weights, a2_at.size()));
  Bf16* b2 = reinterpret_cast<Bf16*>(thread_buffer(ThreadBuffer::kBf16Input, b2_at.size()));
  parallel_for(pairs, [&](int64_t p0, int64_t p1) {
    for (int64_t p = p0; p < p1; ++p) {
      const bool second = 2 * p + 1 < rows;
      bf16::interleave(a + a_at.row({2 * p, 0}, n), second ? a + a_at.row({2 * p + 1, 0}, n) : nullptr, n, second ? n : 0,
                       reinterpret_cast<Bf16*>(a2 + a2_at.row({p, 0}, n)));
      bf16::interleave(b + b_at.row({2 * p, 0}, m), second ? b + b_at.row({2 * p + 1, 0}, m) : nullptr, m, second ? m : 0,
                       b2 + b2_at.row({p, 0}, 2 * m));
    }
  }, 64);
  const auto sums_at = Layout<3>::row_major("tall_gemm_tn partial products [chunk, i, j]", chunks, n, m);
  std::vector<float> partial(chunks > 1 ? size_t(sums_at.size()) : 0);
  float* const sums = chunks > 1 ? partial.data() : y;
  parallel_for(chunks * panels, [&](int64_t s, int64_t e) {
    for (int64_t item = s; item < e; ++item) {
      const int64_t c = item / panels, c0 = (item % panels) * panel;
      const int64_t p0 = c * chunk_pairs, len = std::min(chunk_pairs, pairs - p0);
      const int nv = static_cast<int>(std::min<int64_t>(4, (m - c0) / lanes));
      const int64_t width = nv * lanes;
      const auto out_at = Layout<2>::strided("tall_gemm_tn panel of the result [i, j]", {n, width}, {m, 1});
      float* out = sums + sums_at.block({c, 0, c0}, {1, n, width});
      const Bf16* bc = b2 + b2_at.block({p0, 2 * c0}, {len, 2 * width});
      int64_t i = 0;
      for (; i + bf16::kTallMR <= n; i += bf16::kTallMR)
        bf16::tall_tile_for(bf16::kTallMR, nv)(a2 + a2_at.block({p0, i}, {len, bf16::kTallMR}), n, bc, 2 * m, len,
                                               out + out_at.block({i, 0}, {bf16::kTallMR, width}), m);
      for (; i < n; ++i)
        bf16::tall_tile_for(1, nv)(a2 + a2_at.block({p0, i}, {len, 1}), n, bc, 2 * m, len, out + out_at.block({i, 0}, {1, width}), m);
    }
  });
  if (chunks == 1) return;
  const auto flat_at = Layout<2>::row_major("tall_gemm_tn partial products [chunk, (i, j)]", chunks, n * m);
  parallel_for(n * m, [&](int64_t s, int64_t e) {
    for (int64_t k = s; k < e; ++k) {
      float v = partial[flat_at.at(0, k)];
      for (int64_t c = 1; c < chunks; ++c) v += partial[flat_at.at(c, k)];
      y[k] = v;
    }
  }, 256);
}

void tall_gemm_tn(const float* a, int64_t rows, int64_t n, const float* b, int64_t m, float* y) {
  if (bf16_products() && m % bf16::kLanes == 0) return tall_gemm_tn_bf16(a, rows, n, b, m, y);
  constexpr int64_t panel = kTallPanel;
  const int64_t chunks = (rows + kTallChunk - 1) / kTallChunk, panels = (m + panel - 1) / panel;
  const auto a_at = Layout<2>::row_major("tall_gemm_tn a [row, i]", rows, n);
  const auto b_at = Layout<2>::row_major("tall_gemm_tn b [row, j]", rows, m);
  // Per chunk its product [i, j]. One chunk writes the result directly; several write partial products,
  // added below.
  const auto sums_at = Layout<3>::row_major("tall_gemm_tn partial products [chunk, i, j]", chunks, n, m);
  std::vector<float> partial(chunks > 1 ? size_t(sums_at.size()) : 0);
  float* const sums = chunks > 1 ? partial.data() : y;
  // Work items are (chunk, column panel) pairs: enough of them for every thread even with one chunk.
  parallel_for(chunks * panels, [&](int64_t s, int64_t e) {
    for (int64_t item = s; item < e; ++item) {
      const int64_t c = item / panels, c0 = (item % panels) * panel;
      const int64_t r0 = c * kTallChunk, len = std::min(kTallChunk, rows - r0);
      const int nv = static_cast<int>(std::min<int64_t>(kernels::kMaxNV, (m - c0) / kernels::kVL));
      const int64_t width = nv * kernels::kVL;
      float* out = sums + sums_at.block({c, 0, c0}, {1, n, width});
      const float* ac = a + a_at.block({r0, 0}, {len, n});
      const float* bc = b + b_at.block({r0, c0}, {len, width});
      switch (nv) {
        case 1: tall_panel<1>(ac, n, bc, m, len, out); break;
        case 2: tall_panel<2>(ac, n, bc, m, len, out); break;
        case 3: tall_panel<3>(ac, n, bc, m, len, out); break;
        default: tall_panel<4>(ac, n, bc, m, len, out); break;
      }
    }
  });
  if (chunks == 1) return;
  // Chunks added in order: element k's sum is the same whichever thread computed which chunk.
  const auto flat_at = Layout<2>::row_major("tall_gemm_tn partial products [chunk, (i, j)]", chunks, n * m);
  parallel_for(n * m, [&](int64_t s, int64_t e) {
    for (int64_t k = s; k < e; ++k) {
      float v = partial[flat_at.at(0, k)];
      for (int64_t c = 1; c < chunks; ++c) v += partial[flat_at.at(c, k)];
      y[k] = v;
    }
  }, 256);
}

}  // namespace p2m::nn::detail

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

bool small_gemm_fits(int64_t k, int64_t m) {
  return k >= 1 && k <= kMaxDepth && m % (2 * kernels::kVL) == 0;
}

void small_gemm(const float* a, int64_t n, int64_t k, const float* b, int64_t m, float* y) {
  const int nv = vectors_for(m);
  const int mr = nv == 4 ? 4 : kernels::kMaxMR;
  const int64_t tile = int64_t(nv) * kernels::kVL;
  std::vector<int64_t> off(k);
  for (int64_t r = 0; r < k; ++r) off[r] = r * m;
  const int64_t blocks = (n + mr - 1) / mr;
  parallel_for(blocks, [&](int64_t s, int64_t e) {
    for (int64_t c0 = 0; c0 < m; c0 += tile)  // panels outside: each is read from cache by every row block
      for (int64_t blk = s; blk < e; ++blk) {
        const int64_t r0 = blk * mr;
        const int rows = static_cast<int>(std::min<int64_t>(mr, n - r0));
        kernels::tile_gemm_for(rows, nv)(a + r0 * k, k, b + c0, off.data(), static_cast<int>(k), y + r0 * m + c0, m);
      }
  }, std::max<int64_t>(1, (int64_t(1) << 16) / (mr * k * m)));
}

}  // namespace p2m::nn::detail

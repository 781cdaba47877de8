// Matrix products: Eigen GEMM on raw buffers for large blocks, plain loops for the small batched 3x3s of FK.
#include <Eigen/Core>

#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"

namespace p2m::nn {
namespace {

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MapC = Eigen::Map<const RowMat>;
using MapM = Eigen::Map<RowMat>;

// c[n, m] = a[n, k] b[k, m], row-major, c overwritten.
void gemm(const float* a, const float* b, float* c, int64_t n, int64_t k, int64_t m) {
  if (n * k * m <= 4096) {
    for (int64_t i = 0; i < n; ++i) {
      float* ci = c + i * m;
      for (int64_t j = 0; j < m; ++j) ci[j] = 0.0f;
      for (int64_t p = 0; p < k; ++p) {
        float av = a[i * k + p];
        const float* bp = b + p * m;
        for (int64_t j = 0; j < m; ++j) ci[j] += av * bp[j];
      }
    }
    return;
  }
  MapM(c, n, m).noalias() = MapC(a, n, k) * MapC(b, k, m);
}

}  // namespace

Tensor matmul(const Tensor& a, const Tensor& b) {
  const Shape& sa = a.shape();
  const Shape& sb = b.shape();
  auto mismatch = [&](const char* why) { return std::string(why) + ": " + sa.str() + " x " + sb.str(); };
  P2M_NN_CHECK(sa.rank >= 2 && sb.rank >= 2, "matmul", mismatch("both operands need 2+ dimensions"));
  int64_t n = sa[sa.rank - 2], k = sa[sa.rank - 1], m = sb[sb.rank - 1];
  P2M_NN_CHECK(sb[sb.rank - 2] == k, "matmul", mismatch("inner dimensions differ"));
  bool shared_b = sb.rank == 2;
  if (!shared_b) {
    bool same = sa.rank == sb.rank;
    for (int i = 0; same && i < sa.rank - 2; ++i) same = sa[i] == sb[i];
    P2M_NN_CHECK(same, "matmul", mismatch("batch dimensions must be equal, or b 2-D"));
  }
  int64_t batch = a.numel() / (n * k);
  Shape out = sa;
  out[out.rank - 1] = static_cast<int>(m);
  Tensor y = Tensor::empty(out);
  const float* pa = a.data();
  const float* pb = b.data();
  float* py = y.data();
  if (shared_b && batch > 1) {
    // One tall GEMM, cut into row blocks per thread: [batch*n, k] x [k, m].
    int64_t rows = batch * n;
    parallel_for(rows, [&](int64_t s, int64_t e) { gemm(pa + s * k, pb, py + s * m, e - s, k, m); },
                 std::max<int64_t>(1, 32768 / std::max<int64_t>(1, k * m)));
  } else if (batch == 1) {
    if (n >= 64 && n * k * m >= (1 << 18))
      parallel_for(n, [&](int64_t s, int64_t e) { gemm(pa + s * k, pb, py + s * m, e - s, k, m); }, 16);
    else
      gemm(pa, pb, py, n, k, m);
  } else {
    parallel_for(batch, [&](int64_t s, int64_t e) {
      for (int64_t i = s; i < e; ++i) gemm(pa + i * n * k, pb + i * k * m, py + i * n * m, n, k, m);
    }, std::max<int64_t>(1, 32768 / std::max<int64_t>(1, n * k * m)));
  }
  bool broadcast_b = shared_b && sa.rank > 2;  // b's gradient sums over a's batch dimensions
  return record(y, "matmul", {a, b}, [a, b, broadcast_b, k, m](const Tensor& g, const std::vector<bool>& needs) {
    Tensor da, db;
    if (needs[0]) da = matmul(g, transpose(b, -1, -2));
    if (needs[1]) {
      if (broadcast_b)
        db = matmul(transpose(reshape(a, Shape{-1, static_cast<int>(k)}), 0, 1), reshape(g, Shape{-1, static_cast<int>(m)}));
      else
        db = matmul(transpose(a, -1, -2), g);
    }
    return std::vector<Tensor>{da, db};
  });
}

Tensor linear(const Tensor& x, const Tensor& weight, const Tensor& bias) {
  P2M_NN_CHECK(weight.rank() == 2 && x.rank() >= 2 && x.dim(-1) == weight.dim(1), "linear",
               "input " + x.shape().str() + " does not fit weight " + weight.shape().str() + " [out, in]");
  Tensor y = matmul(x, transpose(weight, 0, 1));
  if (!bias.defined()) return y;
  P2M_NN_CHECK(bias.rank() == 1 && bias.dim(0) == weight.dim(0), "linear",
               "bias " + bias.shape().str() + " for weight " + weight.shape().str());
  return add(y, bias);
}

}  // namespace p2m::nn

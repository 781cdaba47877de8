// Matrix products: Eigen GEMM on raw buffers for large blocks, plain loops for the small batched 3x3s of FK.
#include <Eigen/Core>

#include "retarget/nn/autograd.h"
#include "retarget/nn/layout.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/precision.h"
#include "retarget/nn/small_gemm.h"

namespace p2m::nn {
namespace {

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MapC = Eigen::Map<const RowMat>;
using MapM = Eigen::Map<RowMat>;

// One matrix of a batched product: a [n, k], b [k, m], c [n, m], row-major (made once per batch).
struct MatrixLayouts {
  Layout<2> a, b, c;
};
MatrixLayouts matrix_layouts(int64_t n, int64_t k, int64_t m) {
  return {Layout<2>::row_major("matmul a [n, k]", n, k), Layout<2>::row_major("matmul b [k, m]", k, m),
          Layout<2>::row_major("matmul c [n, m]", n, m)};
}

// c = a b, c overwritten.
void gemm(const float* a, const float* b, float* c, const MatrixLayouts& at) {
  const int64_t n = at.a.extent(0), k = at.a.extent(1), m = at.b.extent(1);
  if (n * k * m <= 4096) {
    for (int64_t i = 0; i < n; ++i) {
      float* ci = c + at.c.row({i, 0}, m);
      for (int64_t j = 0; j < m; ++j) ci[j] = 0.0f;
      for (int64_t p = 0; p < k; ++p) {
        float av = a[at.a.at(i, p)];
        const float* bp = b + at.b.row({p, 0}, m);
        for (int64_t j = 0; j < m; ++j) ci[j] += av * bp[j];
      }
    }
    return;
  }
  MapM(c, n, m).noalias() = MapC(a, n, k) * MapC(b, k, m);
}

}  // namespace

Tensor matmul_2d(const Tensor& a, const Tensor& b, bool trans_a, bool trans_b) {
  auto mismatch = [&](const char* why) {
    return std::string(why) + ": " + a.shape().str() + (trans_a ? "^T" : "") + " x " + b.shape().str() + (trans_b ? "^T" : "");
  };
  P2M_NN_CHECK(a.rank() == 2 && b.rank() == 2, "matmul_2d", mismatch("both operands must be 2-D"));
  int64_t n = trans_a ? a.dim(1) : a.dim(0), k = trans_a ? a.dim(0) : a.dim(1);
  int64_t kb = trans_b ? b.dim(1) : b.dim(0), m = trans_b ? b.dim(0) : b.dim(1);
  P2M_NN_CHECK(k == kb, "matmul_2d", mismatch("inner dimensions differ"));
  Tensor y = Tensor::empty(Shape{static_cast<int>(n), static_cast<int>(m)});
  const auto y_at = Layout<2>::row_major("matmul_2d output [n, m]", n, m);
  MapC ma(a.data(), a.dim(0), a.dim(1)), mb(b.data(), b.dim(0), b.dim(1));
  float* py = y.data();
  if (!trans_a && detail::small_gemm_fits(k, m)) {
    // Many rows times a small matrix: the tile kernels read both in place (Eigen would pack a and clear y).
    if (trans_b && bf16_products() && detail::small_gemm_bf16_fits(k, m)) {
      detail::small_gemm_bf16_wt(a.data(), n, k, b.data(), m, py);
    } else {
      const std::vector<float> bt = trans_b ? detail::transposed(b.data(), m, k) : std::vector<float>{};
      detail::small_gemm(a.data(), n, k, trans_b ? bt.data() : b.data(), m, py);
    }
  } else if (trans_a && !trans_b && detail::tall_gemm_tn_fits(k, n, m)) {
    // A weight gradient over many rows into a narrow result: register tiles, no packing (Eigen packs
    // both operands, which costs as much as the products at these shapes).
    detail::tall_gemm_tn(a.data(), k, n, b.data(), m, py);
  } else if (trans_a && !trans_b && n * m <= 4096 && detail::tall_gemm_tn_fits(k, m, n)) {
    // The same with the narrow side first (e.g. a 6-wide input layer): b^T a, then transposed (only for
    // small results: a large transpose costs more than Eigen's product).
    std::vector<float> yt(size_t(m) * n);
    detail::tall_gemm_tn(b.data(), k, m, a.data(), n, yt.data());
    detail::transpose_into(yt.data(), m, n, py);
  } else {
    // Rows of the result are split across threads; Eigen reads the transposes in place (no copies).
    auto rows = [&](int64_t s, int64_t e) {
      MapM out(py + y_at.block({s, 0}, {e - s, m}), e - s, m);
      if (!trans_a && !trans_b)
        out.noalias() = ma.middleRows(s, e - s) * mb;
      else if (!trans_a)
        out.noalias() = ma.middleRows(s, e - s) * mb.transpose();
      else if (!trans_b)
        out.noalias() = ma.transpose().middleRows(s, e - s) * mb;
      else
        out.noalias() = ma.transpose().middleRows(s, e - s) * mb.transpose();
    };
    if (n * k * m >= (1 << 18))
      parallel_for(n, rows, 16);
    else
      rows(0, n);
  }
  // C = op(A) op(B): dA = dC op(B)^T (or its transpose), dB = op(A)^T dC (or its transpose).
  return record(y, "matmul_2d", {a, b}, [a, b, trans_a, trans_b](const Tensor& g, const std::vector<bool>& needs) {
    Tensor da, db;
    if (needs[0]) da = trans_a ? matmul_2d(b, g, trans_b, true) : matmul_2d(g, b, false, !trans_b);
    if (needs[1]) db = trans_b ? matmul_2d(g, a, true, trans_a) : matmul_2d(a, g, !trans_a, false);
    return std::vector<Tensor>{da, db};
  });
}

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
  if (sa.rank == 2 && sb.rank == 2) return matmul_2d(a, b, false, false);
  if (shared_b) {  // one tall product: [batch * n, k] x [k, m]
    Shape out = sa;
    out[out.rank - 1] = static_cast<int>(m);
    return reshape(matmul_2d(reshape(a, Shape{-1, static_cast<int>(k)}), b, false, false), out);
  }
  int64_t batch = a.numel() / (n * k);
  Shape out = sa;
  out[out.rank - 1] = static_cast<int>(m);
  Tensor y = Tensor::empty(out);
  const auto a_at = Layout<3>::row_major("matmul a [batch, n, k]", batch, n, k);
  const auto b_at = Layout<3>::row_major("matmul b [batch, k, m]", batch, k, m);
  const auto y_at = Layout<3>::row_major("matmul output [batch, n, m]", batch, n, m);
  const MatrixLayouts one = matrix_layouts(n, k, m);
  const float* pa = a.data();
  const float* pb = b.data();
  float* py = y.data();
  parallel_for(batch, [&](int64_t s, int64_t e) {
    for (int64_t i = s; i < e; ++i)
      gemm(pa + a_at.block({i, 0, 0}, {1, n, k}), pb + b_at.block({i, 0, 0}, {1, k, m}), py + y_at.block({i, 0, 0}, {1, n, m}),
           one);
  }, std::max<int64_t>(1, 32768 / std::max<int64_t>(1, n * k * m)));
  return record(y, "matmul", {a, b}, [a, b](const Tensor& g, const std::vector<bool>& needs) {
    Tensor da, db;
    if (needs[0]) da = matmul(g, transpose(b, -1, -2));
    if (needs[1]) db = matmul(transpose(a, -1, -2), g);
    return std::vector<Tensor>{da, db};
  });
}

Tensor linear(const Tensor& x, const Tensor& weight, const Tensor& bias) {
  P2M_NN_CHECK(weight.rank() == 2 && x.rank() >= 2 && x.dim(-1) == weight.dim(1), "linear",
               "input " + x.shape().str() + " does not fit weight " + weight.shape().str() + " [out, in]");
  Shape out = x.shape();
  out[out.rank - 1] = weight.dim(0);
  Tensor y = reshape(matmul_2d(reshape(x, Shape{-1, weight.dim(1)}), weight, false, true), out);
  if (!bias.defined()) return y;
  P2M_NN_CHECK(bias.rank() == 1 && bias.dim(0) == weight.dim(0), "linear",
               "bias " + bias.shape().str() + " for weight " + weight.shape().str());
  return add(y, bias);
}

}  // namespace p2m::nn

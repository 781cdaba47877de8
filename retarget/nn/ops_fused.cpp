// Fused ops for per-row networks: Linear + bias + LeakyReLU in one pass over the product, the
// LeakyReLU mask applied to a gradient, and per-group dot products (one weight row per group).
// Each backward is written with ops (these and matmul_2d / sum_to), so all are twice differentiable.
#include <Eigen/Core>

#include <algorithm>
#include <vector>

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

constexpr int64_t kGrain = 1 << 15;

// The LeakyReLU slope of an element from its output: the activation keeps signs (slope >= 0), so
// y > 0 exactly where the input was.
inline float slope_of(float y, float k) { return k + (1.0f - k) * static_cast<float>(y > 0.0f); }

void check_rows(const char* op, const Tensor& x, const Tensor& w, const Tensor& b) {
  P2M_NN_CHECK(x.rank() == 2 && w.rank() == 2 && x.dim(1) == w.dim(1), op,
               "input " + x.shape().str() + " does not fit weight " + w.shape().str() + " [out, in]");
  P2M_NN_CHECK(b.rank() == 1 && b.dim(0) == w.dim(0), op, "bias " + b.shape().str() + " for weight " + w.shape().str());
}

// The three tensors of the group ops: rows [N, group, f] (one feature row per group), per-group values
// [N, group], weights [group, f].
struct GroupLayouts {
  Layout<3> rows;
  Layout<2> per_group, weights;
};
GroupLayouts group_layouts(int64_t n, int groups, int f) {
  return {Layout<3>::row_major("group rows [N, group, f]", n, groups, f),
          Layout<2>::row_major("group values [N, group]", n, groups),
          Layout<2>::row_major("group weights [group, f]", groups, f)};
}

// sum_k a[k] b[k] in a fixed order: 16 running sums (lane l takes k = l mod 16, ascending), added in
// lane order, then the tail. A single running sum is a chain of dependent adds the compiler may not
// reorder (no -ffast-math); sixteen are one vector.
inline float dot16(const float* a, const float* b, int f) {
  constexpr int kLanes = 16;
  float part[kLanes] = {};
  int k = 0;
  for (; k + kLanes <= f; k += kLanes)
    for (int l = 0; l < kLanes; ++l) part[l] += a[k + l] * b[k + l];
  float acc = 0.0f;
  for (int l = 0; l < kLanes; ++l) acc += part[l];
  for (; k < f; ++k) acc += a[k] * b[k];
  return acc;
}

// Raw kernels: out [N, G] = sum_f x[n, g, f] w[g, f]; out [N, G, F] = s[n, g] w[g, f];
// out [G, F] = sum_n s[n, g] x[n, g, f] (n ascending).
void group_dot_values(const float* x, const float* w, float* out, int64_t n, int groups, int f) {
  const GroupLayouts at = group_layouts(n, groups, f);
  parallel_for(n, [&](int64_t s, int64_t e) {
    for (int64_t r = s; r < e; ++r)
      for (int g = 0; g < groups; ++g)
        out[at.per_group.at(r, g)] = dot16(x + at.rows.row({r, g, 0}, f), w + at.weights.row({g, 0}, f), f);
  }, std::max<int64_t>(1, kGrain / (int64_t(groups) * f)));
}

void group_scale_values(const float* s, const float* w, float* out, int64_t n, int groups, int f) {
  const GroupLayouts at = group_layouts(n, groups, f);
  parallel_for(n, [&](int64_t b, int64_t e) {
    for (int64_t r = b; r < e; ++r)
      for (int g = 0; g < groups; ++g) {
        const float v = s[at.per_group.at(r, g)];
        const float* wr = w + at.weights.row({g, 0}, f);
        float* o = out + at.rows.row({r, g, 0}, f);
        for (int k = 0; k < f; ++k) o[k] = v * wr[k];
      }
  }, std::max<int64_t>(1, kGrain / (int64_t(groups) * f)));
}

void group_weight_grad_values(const float* s, const float* x, float* out, int64_t n, int groups, int f) {
  const GroupLayouts at = group_layouts(n, groups, f);
  parallel_for(groups, [&](int64_t g0, int64_t g1) {
    for (int64_t g = g0; g < g1; ++g) {
      float* o = out + at.weights.row({g, 0}, f);
      std::fill_n(o, f, 0.0f);
      for (int64_t r = 0; r < n; ++r) {
        const float v = s[at.per_group.at(r, g)];
        const float* xr = x + at.rows.row({r, g, 0}, f);
        for (int k = 0; k < f; ++k) o[k] += v * xr[k];
      }
    }
  });
}

// Without a graph: d_pre = g * slope(y) over [n, m] rows and its column sums (a bias gradient) in the
// same pass, instead of a second pass over d_pre. Rows go in fixed blocks, each block sums in double,
// and blocks are added in order: the result does not depend on the thread count.
Tensor masked_grad_and_column_sums(const Tensor& g, const Tensor& y, float k, Tensor* column_sums) {
  const int64_t n = g.dim(0), m = g.dim(1);
  constexpr int64_t kBlockRows = 256;
  const int64_t blocks = (n + kBlockRows - 1) / kBlockRows;
  Tensor out = Tensor::empty(g.shape());
  const auto rows_at = Layout<2>::row_major("masked_grad_and_column_sums rows [n, m]", n, m);
  const auto partial_at = Layout<2>::row_major("masked_grad_and_column_sums block sums [block, m]", blocks, m);
  std::vector<double> partial(size_t(partial_at.size()), 0.0);
  const float* pg = g.data();
  const float* py = y.data();
  float* po = out.data();
  parallel_for(blocks, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) {
      double* acc = partial.data() + partial_at.row({b, 0}, m);
      for (int64_t r = b * kBlockRows; r < std::min(n, (b + 1) * kBlockRows); ++r) {
        const int64_t row = rows_at.row({r, 0}, m);
        const float* gr = pg + row;
        const float* yr = py + row;
        float* orow = po + row;
        for (int64_t j = 0; j < m; ++j) {
          const float v = gr[j] * slope_of(yr[j], k);
          orow[j] = v;
          acc[j] += v;
        }
      }
    }
  }, std::max<int64_t>(1, kGrain / (kBlockRows * m)));
  *column_sums = Tensor::empty(Shape{static_cast<int>(m)});
  for (int64_t j = 0; j < m; ++j) {
    double s = 0;
    for (int64_t b = 0; b < blocks; ++b) s += partial[partial_at.at(b, j)];
    column_sums->data()[j] = static_cast<float>(s);
  }
  return out;
}

}  // namespace

Tensor leaky_relu_grad(const Tensor& g, const Tensor& y, float negative_slope) {
  P2M_NN_CHECK(g.shape() == y.shape(), "leaky_relu_grad", "gradient " + g.shape().str() + " for output " + y.shape().str());
  P2M_NN_CHECK(negative_slope >= 0.0f, "leaky_relu_grad", "needs a slope >= 0 (the mask is read from the output's sign)");
  const float k = negative_slope;
  Tensor out = Tensor::empty(g.shape());
  const float* pg = g.data();
  const float* py = y.data();
  float* po = out.data();
  parallel_for(g.numel(), [&](int64_t s, int64_t e) {
    for (int64_t i = s; i < e; ++i) po[i] = pg[i] * slope_of(py[i], k);
  }, kGrain);
  // Linear in g with a piecewise-constant coefficient: its backward is itself; y only selects the mask.
  Tensor mask = y.detach();
  return record(out, "leaky_relu_grad", {g}, [mask, k](const Tensor& gg, const std::vector<bool>&) {
    return std::vector<Tensor>{leaky_relu_grad(gg, mask, k)};
  });
}

Tensor linear_leaky_relu(const Tensor& x, const Tensor& weight, const Tensor& bias, float negative_slope) {
  check_rows("linear_leaky_relu", x, weight, bias);
  P2M_NN_CHECK(negative_slope >= 0.0f, "linear_leaky_relu", "needs a slope >= 0");
  const int64_t n = x.dim(0), k = x.dim(1), m = weight.dim(0);
  const float slope = negative_slope;
  Tensor y = Tensor::empty(Shape{static_cast<int>(n), static_cast<int>(m)});
  const auto y_at = Layout<2>::row_major("linear_leaky_relu output [n, m]", n, m);
  MapC mx(x.data(), n, k), mw(weight.data(), m, k);
  const float* pb = bias.data();
  float* py = y.data();
  // Bias and activation on rows [s, e) of the product.
  auto activate = [&](int64_t s, int64_t e) {
    for (int64_t r = s; r < e; ++r) {
      float* yr = py + y_at.row({r, 0}, m);
      for (int64_t j = 0; j < m; ++j) {
        const float v = yr[j] + pb[j];
        yr[j] = std::max(v, 0.0f) + slope * std::min(v, 0.0f);
      }
    }
  };
  // Per block of rows: the product, then bias and activation while the block is still in cache.
  auto rows = [&](int64_t s, int64_t e) {
    MapM out(py + y_at.block({s, 0}, {e - s, m}), e - s, m);
    out.noalias() = mx.middleRows(s, e - s) * mw.transpose();
    activate(s, e);
  };
  if (bf16_products() && detail::small_gemm_bf16_fits(k, m)) {
    // bf16 products: bias and activation on each tile as it is finished (no second pass over y).
    const detail::BiasLeakyRelu epilogue{pb, slope};
    detail::small_gemm_bf16_wt(x.data(), n, k, weight.data(), m, py, &epilogue);
  } else if (detail::small_gemm_fits(k, m)) {
    // Many rows times a small weight: tile kernels on the transposed weight, then bias and activation.
    const std::vector<float> wt = detail::transposed(weight.data(), m, k);
    detail::small_gemm(x.data(), n, k, wt.data(), m, py);
    parallel_for(n, activate, std::max<int64_t>(1, kGrain / m));
  } else if (n * k * m >= (1 << 18)) {
    parallel_for(n, rows, 16);
  } else {
    rows(0, n);
  }
  Tensor y_values = y.detach();  // the mask source; a detached view, so the node does not own itself
  const int out_features = static_cast<int>(m);
  return record(y, "linear_leaky_relu", {x, weight, bias},
                [x, weight, y_values, slope, out_features](const Tensor& g, const std::vector<bool>& needs) {
                  Tensor d_pre, d_bias;
                  if (needs[2] && !grad_enabled()) {
                    d_pre = masked_grad_and_column_sums(g, y_values, slope, &d_bias);
                  } else {
                    d_pre = leaky_relu_grad(g, y_values, slope);
                    if (needs[2]) d_bias = sum_to(d_pre, Shape{out_features});
                  }
                  return std::vector<Tensor>{needs[0] ? matmul_2d(d_pre, weight, false, false) : Tensor(),
                                             needs[1] ? matmul_2d(d_pre, x, true, false) : Tensor(),
                                             d_bias};
                });
}

Tensor group_dot(const Tensor& rows, const Tensor& weight) {
  P2M_NN_CHECK(rows.rank() == 3 && weight.rank() == 2 && rows.dim(1) == weight.dim(0) && rows.dim(2) == weight.dim(1),
               "group_dot", "rows " + rows.shape().str() + " do not fit weights " + weight.shape().str() + " [groups, features]");
  const int64_t n = rows.dim(0);
  const int groups = rows.dim(1), f = rows.dim(2);
  Tensor out = Tensor::empty(Shape{static_cast<int>(n), groups});
  group_dot_values(rows.data(), weight.data(), out.data(), n, groups, f);
  return record(out, "group_dot", {rows, weight}, [rows, weight](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? group_scale(g, weight) : Tensor(),
                               needs[1] ? group_dot_weight_grad(g, rows) : Tensor()};
  });
}

Tensor group_scale(const Tensor& per_group, const Tensor& weight) {
  P2M_NN_CHECK(per_group.rank() == 2 && weight.rank() == 2 && per_group.dim(1) == weight.dim(0), "group_scale",
               "per-group values " + per_group.shape().str() + " do not fit weights " + weight.shape().str());
  const int64_t n = per_group.dim(0);
  const int groups = weight.dim(0), f = weight.dim(1);
  Tensor out = Tensor::empty(Shape{static_cast<int>(n), groups, f});
  group_scale_values(per_group.data(), weight.data(), out.data(), n, groups, f);
  return record(out, "group_scale", {per_group, weight},
                [per_group, weight](const Tensor& g, const std::vector<bool>& needs) {
                  return std::vector<Tensor>{needs[0] ? group_dot(g, weight) : Tensor(),
                                             needs[1] ? group_dot_weight_grad(per_group, g) : Tensor()};
                });
}

Tensor group_dot_weight_grad(const Tensor& per_group, const Tensor& rows) {
  P2M_NN_CHECK(rows.rank() == 3, "group_dot_weight_grad", "rows must be [N, groups, features]; found " + rows.shape().str());
  const int64_t n = rows.dim(0);
  const int groups = rows.dim(1), f = rows.dim(2);
  P2M_NN_CHECK(per_group.rank() == 2 && per_group.dim(0) == n && per_group.dim(1) == groups, "group_dot_weight_grad",
               "per-group values " + per_group.shape().str() + " for rows " + rows.shape().str());
  Tensor out = Tensor::empty(Shape{groups, f});
  group_weight_grad_values(per_group.data(), rows.data(), out.data(), n, groups, f);
  return record(out, "group_dot_weight_grad", {per_group, rows},
                [per_group, rows](const Tensor& g, const std::vector<bool>& needs) {
                  return std::vector<Tensor>{needs[0] ? group_dot(rows, g) : Tensor(),
                                             needs[1] ? group_scale(per_group, g) : Tensor()};
                });
}

}  // namespace p2m::nn

// Data-movement and reduction ops, each a LinearMap whose adjoint is its backward.
#include <algorithm>
#include <cstring>
#include <numeric>

#include "retarget/nn/autograd.h"
#include "retarget/nn/linear_map.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/shape_layouts.h"

namespace p2m::nn {

int normalize_axis(int axis, int rank, const char* op) {
  int a = axis < 0 ? axis + rank : axis;
  P2M_NN_CHECK(a >= 0 && a < rank, op, "axis " + std::to_string(axis) + " out of range for rank " + std::to_string(rank));
  return a;
}

Tensor apply_map(const std::shared_ptr<const LinearMap>& map, const Tensor& x, bool adjoint) {
  const Shape& want = adjoint ? map->out_shape : map->in_shape;
  P2M_NN_CHECK(x.shape() == want, map->name(), "input " + x.shape().str() + " where the map expects " + want.str());
  Tensor y = Tensor::empty(adjoint ? map->in_shape : map->out_shape);
  if (adjoint)
    map->adjoint(x.data(), y.data());
  else
    map->forward(x.data(), y.data());
  return record(y, map->name(), {x}, [map, adjoint](const Tensor& g, const std::vector<bool>&) {
    return std::vector<Tensor>{apply_map(map, g, !adjoint)};
  });
}

namespace {

constexpr int64_t kGrain = 1 << 14;

// in = the big shape, out = the reduced shape (same rank after left padding, 1 where summed).
class SumToMap final : public LinearMap {
 public:
  SumToMap(Shape in, Shape out) : LinearMap(in, out) {
    P2M_NN_CHECK(out.rank <= in.rank, "sum_to", "cannot reduce " + in.str() + " to larger rank " + out.str());
    x_ = padded4("sum_to input", in);
    const Layout<4> o = padded4("sum_to output", out);
    for (int i = 0; i < 4; ++i)
      P2M_NN_CHECK(o.extent(i) == x_.extent(i) || o.extent(i) == 1, "sum_to", "cannot reduce " + in.str() + " to " + out.str());
    sums_ = broadcast4("sum_to output over the input's axes", out, in);
    split_ = -1;
    for (int i = 0; i < 4; ++i)
      if (sums_.stride(i) != 0 && x_.extent(i) > 1) {
        split_ = i;
        break;
      }
  }
  const char* name() const override { return "sum_to"; }

  void forward(const float* x, float* y) const override {
    int64_t n_out = out_shape.numel();
    std::vector<double> acc(static_cast<size_t>(n_out), 0.0);
    // Walk x in memory order; split over the first kept axis so outputs are disjoint per thread
    // and each output sums its terms in the same order whatever the thread count.
    auto body = [&](int64_t s, int64_t e) {
      std::array<int64_t, 4> lo{0, 0, 0, 0}, hi{x_.extent(0), x_.extent(1), x_.extent(2), x_.extent(3)};
      if (split_ >= 0) lo[split_] = s, hi[split_] = e;
      for (int64_t i0 = lo[0]; i0 < hi[0]; ++i0)
        for (int64_t i1 = lo[1]; i1 < hi[1]; ++i1)
          for (int64_t i2 = lo[2]; i2 < hi[2]; ++i2) {
            const float* row = x + x_.row({i0, i1, i2, 0}, hi[3]);
            double* out = acc.data() + sums_.row({i0, i1, i2, 0}, hi[3]);
            // The last axis may be the split one (x [N, C] summed to [C]): honour its range.
            if (sums_.stride(3) == 0) {
              double s3 = 0;
              for (int64_t i3 = lo[3]; i3 < hi[3]; ++i3) s3 += row[i3];
              out[0] += s3;
            } else {
              for (int64_t i3 = lo[3]; i3 < hi[3]; ++i3) out[i3] += row[i3];
            }
          }
    };
    if (split_ >= 0)
      parallel_for(x_.extent(split_), body, std::max<int64_t>(1, kGrain * x_.extent(split_) / std::max<int64_t>(1, in_shape.numel())));
    else
      body(0, 1);
    for (int64_t i = 0; i < n_out; ++i) y[i] = static_cast<float>(acc[i]);
  }

  void adjoint(const float* y, float* x) const override {
    const int64_t d1 = x_.extent(1), d2 = x_.extent(2), d3 = x_.extent(3);
    const int64_t s3 = sums_.stride(3);
    parallel_for(x_.extent(0) * d1 * d2, [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        int64_t i2 = r % d2, i1 = (r / d2) % d1, i0 = r / (d2 * d1);
        const float* src = y + sums_.row({i0, i1, i2, 0}, d3);
        float* dst = x + x_.row({i0, i1, i2, 0}, d3);
        for (int64_t i3 = 0; i3 < d3; ++i3) dst[i3] = src[i3 * s3];
      }
    }, std::max<int64_t>(1, kGrain / std::max<int64_t>(1, d3)));
  }

 private:
  Layout<4> x_;     // the input, padded to four axes
  Layout<4> sums_;  // the output over the input's axes: stride 0 along the summed ones
  int split_;
};

class PermuteMap final : public LinearMap {
 public:
  PermuteMap(Shape in, Shape out, std::array<int, 4> order4) : LinearMap(in, out) {
    const Layout<4> x = padded4("permute input", in);
    y_ = padded4("permute output", out);
    std::array<int64_t, 4> extents{}, strides{};
    for (int i = 0; i < 4; ++i) extents[i] = y_.extent(i), strides[i] = x.stride(order4[i]);
    x_in_y_ = Layout<4>::strided("permute input over the output's axes", extents, strides);
  }
  const char* name() const override { return "permute"; }
  void forward(const float* x, float* y) const override { run(x, y, false); }
  void adjoint(const float* y, float* x) const override { run(y, x, true); }

 private:
  void run(const float* a, float* b, bool back) const {
    const int64_t d1 = y_.extent(1), d2 = y_.extent(2), d3 = y_.extent(3);
    const int64_t s3 = x_in_y_.stride(3);
    parallel_for(y_.extent(0) * d1 * d2, [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        int64_t i2 = r % d2, i1 = (r / d2) % d1, i0 = r / (d2 * d1);
        int64_t base = x_in_y_.row({i0, i1, i2, 0}, d3);
        int64_t yo = y_.row({i0, i1, i2, 0}, d3);
        if (!back)
          for (int64_t i3 = 0; i3 < d3; ++i3) b[yo + i3] = a[base + i3 * s3];
        else
          for (int64_t i3 = 0; i3 < d3; ++i3) b[base + i3 * s3] = a[yo + i3];
      }
    }, std::max<int64_t>(1, kGrain / std::max<int64_t>(1, d3)));
  }
  Layout<4> y_;       // the output, padded to four axes
  Layout<4> x_in_y_;  // the input indexed by the output's axes (its strides permuted)
};

class SliceMap final : public LinearMap {
 public:
  SliceMap(Shape in, Shape out, int axis, int begin)
      : LinearMap(in, out),
        x_(around_axis("slice input [outer, n, inner]", in, axis)),
        y_(around_axis("slice output [outer, n, inner]", out, axis)),
        begin_(begin) {}
  const char* name() const override { return "slice"; }
  void forward(const float* x, float* y) const override {
    const int64_t len = y_.extent(1), inner = y_.extent(2);
    for (int64_t o = 0; o < y_.extent(0); ++o)
      std::memcpy(y + y_.block({o, 0, 0}, {1, len, inner}), x + x_.block({o, begin_, 0}, {1, len, inner}), sizeof(float) * len * inner);
  }
  void adjoint(const float* y, float* x) const override {
    const int64_t len = y_.extent(1), inner = y_.extent(2);
    std::fill_n(x, in_shape.numel(), 0.0f);
    for (int64_t o = 0; o < y_.extent(0); ++o)
      std::memcpy(x + x_.block({o, begin_, 0}, {1, len, inner}), y + y_.block({o, 0, 0}, {1, len, inner}), sizeof(float) * len * inner);
  }

 private:
  Layout<3> x_, y_;
  int64_t begin_;
};

class IndexSelectMap final : public LinearMap {
 public:
  IndexSelectMap(Shape in, Shape out, int axis, std::vector<int> index)
      : LinearMap(in, out),
        x_(around_axis("index_select input [outer, n, inner]", in, axis)),
        y_(around_axis("index_select output [outer, index, inner]", out, axis)),
        index_(std::move(index)) {}
  const char* name() const override { return "index_select"; }
  void forward(const float* x, float* y) const override {
    const int64_t m = static_cast<int64_t>(index_.size()), inner = y_.extent(2);
    for (int64_t o = 0; o < y_.extent(0); ++o)
      for (int64_t j = 0; j < m; ++j)
        std::memcpy(y + y_.row({o, j, 0}, inner), x + x_.row({o, index_[j], 0}, inner), sizeof(float) * inner);
  }
  void adjoint(const float* y, float* x) const override {  // index_add, in index order
    std::fill_n(x, in_shape.numel(), 0.0f);
    const int64_t m = static_cast<int64_t>(index_.size()), inner = y_.extent(2);
    for (int64_t o = 0; o < y_.extent(0); ++o)
      for (int64_t j = 0; j < m; ++j) {
        float* dst = x + x_.row({o, index_[j], 0}, inner);
        const float* src = y + y_.row({o, j, 0}, inner);
        for (int64_t i = 0; i < inner; ++i) dst[i] += src[i];
      }
  }

 private:
  Layout<3> x_, y_;
  std::vector<int> index_;
};

class CumsumMap final : public LinearMap {
 public:
  CumsumMap(Shape s, int axis) : LinearMap(s, s), v_(around_axis("cumsum [outer, n, inner]", s, axis)) {}
  const char* name() const override { return "cumsum"; }
  void forward(const float* x, float* y) const override {
    for (int64_t o = 0; o < v_.extent(0); ++o)
      for (int64_t i = 0; i < v_.extent(2); ++i) {
        double acc = 0;
        for (int64_t j = 0; j < v_.extent(1); ++j) {
          const int64_t k = v_.at(o, j, i);
          acc += x[k];
          y[k] = static_cast<float>(acc);
        }
      }
  }
  void adjoint(const float* y, float* x) const override {  // reverse cumulative sum
    for (int64_t o = 0; o < v_.extent(0); ++o)
      for (int64_t i = 0; i < v_.extent(2); ++i) {
        double acc = 0;
        for (int64_t j = v_.extent(1) - 1; j >= 0; --j) {
          const int64_t k = v_.at(o, j, i);
          acc += y[k];
          x[k] = static_cast<float>(acc);
        }
      }
  }

 private:
  Layout<3> v_;
};

class PadReflectMap final : public LinearMap {
 public:
  PadReflectMap(Shape in, Shape out, int64_t rows, int t, int pad)
      : LinearMap(in, out),
        x_(Layout<2>::row_major("pad_reflect input [row, t]", rows, t)),
        y_(Layout<2>::row_major("pad_reflect output [row, t]", rows, t + 2 * pad)),
        t_(t),
        pad_(pad) {}
  const char* name() const override { return "pad_reflect"; }
  int src(int u) const {
    int i = u - pad_;
    return i < 0 ? -i : (i >= t_ ? 2 * (t_ - 1) - i : i);
  }
  void forward(const float* x, float* y) const override {
    int tp = t_ + 2 * pad_;
    parallel_for(x_.extent(0), [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        const float* a = x + x_.row({r, 0}, t_);
        float* b = y + y_.row({r, 0}, tp);
        for (int u = 0; u < pad_; ++u) b[u] = a[src(u)];
        std::memcpy(b + pad_, a, sizeof(float) * t_);
        for (int u = pad_ + t_; u < tp; ++u) b[u] = a[src(u)];
      }
    }, 256);
  }
  void adjoint(const float* y, float* x) const override {
    int tp = t_ + 2 * pad_;
    parallel_for(x_.extent(0), [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        const float* b = y + y_.row({r, 0}, tp);
        float* a = x + x_.row({r, 0}, t_);
        std::memcpy(a, b + pad_, sizeof(float) * t_);
        for (int u = 0; u < pad_; ++u) a[src(u)] += b[u];
        for (int u = pad_ + t_; u < tp; ++u) a[src(u)] += b[u];
      }
    }, 256);
  }

 private:
  Layout<2> x_, y_;
  int t_, pad_;
};

// Linear x2 with align_corners = false: y[2j] = .25 x[j-1] + .75 x[j], y[2j+1] = .75 x[j] + .25 x[j+1],
// clamped at the ends.
class Upsample2Map final : public LinearMap {
 public:
  Upsample2Map(Shape in, Shape out, int64_t rows, int t)
      : LinearMap(in, out),
        x_(Layout<2>::row_major("upsample2_linear input [row, t]", rows, t)),
        y_(Layout<2>::row_major("upsample2_linear output [row, t]", rows, 2 * t)),
        t_(t) {}
  const char* name() const override { return "upsample2_linear"; }
  void forward(const float* x, float* y) const override {
    parallel_for(x_.extent(0), [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        const float* a = x + x_.row({r, 0}, t_);
        float* b = y + y_.row({r, 0}, 2 * t_);
        for (int j = 0; j < t_; ++j) {
          float prev = a[j > 0 ? j - 1 : 0], next = a[j + 1 < t_ ? j + 1 : t_ - 1];
          b[2 * j] = 0.25f * prev + 0.75f * a[j];
          b[2 * j + 1] = 0.75f * a[j] + 0.25f * next;
        }
      }
    }, 256);
  }
  void adjoint(const float* y, float* x) const override {
    parallel_for(x_.extent(0), [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        const float* b = y + y_.row({r, 0}, 2 * t_);
        float* a = x + x_.row({r, 0}, t_);
        std::fill_n(a, t_, 0.0f);
        for (int j = 0; j < t_; ++j) {
          a[j > 0 ? j - 1 : 0] += 0.25f * b[2 * j];
          a[j] += 0.75f * b[2 * j] + 0.75f * b[2 * j + 1];
          a[j + 1 < t_ ? j + 1 : t_ - 1] += 0.25f * b[2 * j + 1];
        }
      }
    }, 256);
  }

 private:
  Layout<2> x_, y_;
  int t_;
};

}  // namespace

Tensor sum_to(const Tensor& x, const Shape& shape) {
  if (x.shape() == shape) return x;
  return apply_map(std::make_shared<SumToMap>(x.shape(), shape), x);
}

Tensor expand(const Tensor& x, const Shape& shape) {
  if (x.shape() == shape) return x;
  return apply_map(std::make_shared<SumToMap>(shape, x.shape()), x, true);
}

Tensor sum(const Tensor& x) { return sum_to(x, Shape{}); }

Tensor mean(const Tensor& x) { return mul_scalar(sum(x), 1.0f / static_cast<float>(std::max<int64_t>(1, x.numel()))); }

Tensor sum(const Tensor& x, int axis, bool keepdim) {
  int a = normalize_axis(axis, x.rank(), "sum");
  Shape kept = x.shape();
  kept[a] = 1;
  Tensor s = sum_to(x, kept);
  if (keepdim) return s;
  std::vector<int> dims;
  for (int i = 0; i < x.rank(); ++i)
    if (i != a) dims.push_back(x.shape()[i]);
  return reshape(s, Shape::of(dims));
}

Tensor mean(const Tensor& x, int axis, bool keepdim) {
  int a = normalize_axis(axis, x.rank(), "mean");
  return mul_scalar(sum(x, axis, keepdim), 1.0f / static_cast<float>(std::max(1, x.shape()[a])));
}

Tensor norm(const Tensor& x, int axis, bool keepdim, float eps) {
  Tensor s = sum(square(x), axis, keepdim);
  return sqrt(eps != 0.0f ? add_scalar(s, eps) : s);
}

Tensor normalize(const Tensor& x, int axis, float eps) { return div(x, norm(x, axis, true, eps)); }

Tensor reshape(const Tensor& x, const Shape& shape) {
  Shape s = shape;
  int64_t known = 1;
  int free = -1;
  for (int i = 0; i < s.rank; ++i) {
    if (s[i] == -1) {
      P2M_NN_CHECK(free < 0, "reshape", "at most one -1 in " + shape.str());
      free = i;
    } else {
      known *= s[i];
    }
  }
  if (free >= 0 && known > 0) s[free] = static_cast<int>(x.numel() / known);
  P2M_NN_CHECK(s.numel() == x.numel(), "reshape", "cannot view " + x.shape().str() + " as " + shape.str());
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = s;
  impl->data = x.impl()->data;  // contiguous: a reshape is a new view of the same floats
  Shape from = x.shape();
  return record(Tensor(std::move(impl)), "reshape", {x}, [from](const Tensor& g, const std::vector<bool>&) {
    return std::vector<Tensor>{reshape(g, from)};
  });
}

Tensor permute(const Tensor& x, const std::vector<int>& order) {
  int r = x.rank();
  P2M_NN_CHECK(static_cast<int>(order.size()) == r, "permute",
               "order has " + std::to_string(order.size()) + " entries for shape " + x.shape().str());
  std::vector<bool> seen(r, false);
  Shape out = x.shape();
  std::array<int, 4> order4{0, 1, 2, 3};
  bool identity = true;
  for (int i = 0; i < r; ++i) {
    P2M_NN_CHECK(order[i] >= 0 && order[i] < r && !seen[order[i]], "permute", "order is not a permutation of 0.." + std::to_string(r - 1));
    seen[order[i]] = true;
    out[i] = x.shape()[order[i]];
    order4[4 - r + i] = 4 - r + order[i];
    identity = identity && order[i] == i;
  }
  if (identity) return x;
  return apply_map(std::make_shared<PermuteMap>(x.shape(), out, order4), x);
}

Tensor transpose(const Tensor& x, int a, int b) {
  int r = x.rank();
  a = normalize_axis(a, r, "transpose");
  b = normalize_axis(b, r, "transpose");
  std::vector<int> order(r);
  std::iota(order.begin(), order.end(), 0);
  std::swap(order[a], order[b]);
  return permute(x, order);
}

Tensor slice(const Tensor& x, int axis, int begin, int end) {
  int a = normalize_axis(axis, x.rank(), "slice");
  int n = x.shape()[a];
  P2M_NN_CHECK(0 <= begin && begin <= end && end <= n, "slice",
               "range [" + std::to_string(begin) + ", " + std::to_string(end) + ") outside axis " + std::to_string(a) +
                   " of " + x.shape().str());
  Shape out = x.shape();
  out[a] = end - begin;
  if (out == x.shape()) return x;
  return apply_map(std::make_shared<SliceMap>(x.shape(), out, a, begin), x);
}

Tensor concat(const std::vector<Tensor>& xs, int axis) {
  P2M_NN_CHECK(!xs.empty(), "concat", "needs at least one tensor");
  int a = normalize_axis(axis, xs[0].rank(), "concat");
  Shape out = xs[0].shape();
  out[a] = 0;
  for (const Tensor& t : xs) {
    Shape s = t.shape();
    bool ok = s.rank == out.rank;
    for (int i = 0; ok && i < s.rank; ++i) ok = i == a || s[i] == out[i];
    P2M_NN_CHECK(ok, "concat", "shape " + s.str() + " does not match " + xs[0].shape().str() + " outside axis " + std::to_string(a));
    out[a] += s[a];
  }
  Tensor y = Tensor::empty(out);
  const Layout<3> y_at = around_axis("concat output [outer, n, inner]", out, a);
  const int64_t inner = y_at.extent(2);
  int64_t offset = 0;
  std::vector<int> begins;
  for (const Tensor& t : xs) {
    const Layout<3> t_at = around_axis("concat input [outer, n, inner]", t.shape(), a);
    const int64_t len = t_at.extent(1);
    begins.push_back(static_cast<int>(offset));
    for (int64_t o = 0; o < y_at.extent(0); ++o)
      std::memcpy(y.data() + y_at.block({o, offset, 0}, {1, len, inner}), t.data() + t_at.block({o, 0, 0}, {1, len, inner}),
                  sizeof(float) * len * inner);
    offset += len;
  }
  std::vector<int> lens;
  for (const Tensor& t : xs) lens.push_back(t.shape()[a]);
  return record(y, "concat", xs, [a, begins, lens](const Tensor& g, const std::vector<bool>& needs) {
    std::vector<Tensor> grads(lens.size());
    for (size_t i = 0; i < lens.size(); ++i)
      if (needs[i]) grads[i] = slice(g, a, begins[i], begins[i] + lens[i]);
    return grads;
  });
}

Tensor stack(const std::vector<Tensor>& xs, int axis) {
  P2M_NN_CHECK(!xs.empty(), "stack", "needs at least one tensor");
  int r = xs[0].rank();
  P2M_NN_CHECK(r < kMaxDims, "stack", "result would exceed 4 dimensions: " + xs[0].shape().str());
  int a = axis < 0 ? axis + r + 1 : axis;
  P2M_NN_CHECK(a >= 0 && a <= r, "stack", "axis " + std::to_string(axis) + " out of range");
  std::vector<Tensor> parts;
  for (const Tensor& t : xs) {
    P2M_NN_CHECK(t.shape() == xs[0].shape(), "stack", "shapes " + t.shape().str() + " and " + xs[0].shape().str() + " differ");
    std::vector<int> dims;
    for (int i = 0; i < r; ++i) {
      if (i == a) dims.push_back(1);
      dims.push_back(t.shape()[i]);
    }
    if (a == r) dims.push_back(1);
    parts.push_back(reshape(t, Shape::of(dims)));
  }
  return concat(parts, a);
}

Tensor index_select(const Tensor& x, int axis, const std::vector<int>& index) {
  int a = normalize_axis(axis, x.rank(), "index_select");
  for (int i : index)
    P2M_NN_CHECK(i >= 0 && i < x.shape()[a], "index_select",
                 "index " + std::to_string(i) + " outside axis " + std::to_string(a) + " of " + x.shape().str());
  Shape out = x.shape();
  out[a] = static_cast<int>(index.size());
  return apply_map(std::make_shared<IndexSelectMap>(x.shape(), out, a, index), x);
}

Tensor cumsum(const Tensor& x, int axis) {
  int a = normalize_axis(axis, x.rank(), "cumsum");
  return apply_map(std::make_shared<CumsumMap>(x.shape(), a), x);
}

Tensor pad_reflect(const Tensor& x, int pad) {
  P2M_NN_CHECK(x.rank() >= 1, "pad_reflect", "needs at least one dimension");
  int t = x.dim(-1);
  P2M_NN_CHECK(pad >= 0 && pad < t, "pad_reflect",
               "pad " + std::to_string(pad) + " must be below the length " + std::to_string(t) + " of " + x.shape().str());
  if (pad == 0) return x;
  Shape out = x.shape();
  out[out.rank - 1] = t + 2 * pad;
  return apply_map(std::make_shared<PadReflectMap>(x.shape(), out, x.numel() / t, t, pad), x);
}

Tensor upsample2_linear(const Tensor& x) {
  P2M_NN_CHECK(x.rank() >= 1 && x.dim(-1) >= 1, "upsample2_linear", "needs a non-empty last axis; found " + x.shape().str());
  int t = x.dim(-1);
  Shape out = x.shape();
  out[out.rank - 1] = 2 * t;
  return apply_map(std::make_shared<Upsample2Map>(x.shape(), out, x.numel() / t, t), x);
}

}  // namespace p2m::nn

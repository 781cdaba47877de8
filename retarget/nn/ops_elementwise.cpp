// Elementwise ops with broadcasting; backward of a broadcast input sums the stretched dimensions away.
#include <algorithm>
#include <cmath>

#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/shape_layouts.h"

namespace p2m::nn {
namespace {

constexpr int64_t kGrain = 1 << 15;

Shape broadcast_shape(const Shape& a, const Shape& b, const char* op) {
  Shape out;
  out.rank = std::max(a.rank, b.rank);
  for (int i = 0; i < out.rank; ++i) {
    int da = i < out.rank - a.rank ? 1 : a[i - (out.rank - a.rank)];
    int db = i < out.rank - b.rank ? 1 : b[i - (out.rank - b.rank)];
    P2M_NN_CHECK(da == db || da == 1 || db == 1, op,
                 "shapes " + a.str() + " and " + b.str() + " do not broadcast (dimension " + std::to_string(i) + ")");
    out[i] = da == 1 ? db : da;
  }
  return out;
}

template <class F>
Tensor binary_values(const Tensor& a, const Tensor& b, const char* op, F f) {
  Shape shape = broadcast_shape(a.shape(), b.shape(), op);
  Tensor out = Tensor::empty(shape);
  float* y = out.data();
  const float* pa = a.data();
  const float* pb = b.data();
  int64_t n = out.numel();
  if (a.shape() == b.shape()) {
    parallel_for(n, [&](int64_t s, int64_t e) {
      for (int64_t i = s; i < e; ++i) y[i] = f(pa[i], pb[i]);
    }, kGrain);
  } else if (b.numel() == 1 && a.numel() == n) {
    float vb = pb[0];
    parallel_for(n, [&](int64_t s, int64_t e) {
      for (int64_t i = s; i < e; ++i) y[i] = f(pa[i], vb);
    }, kGrain);
  } else if (a.numel() == 1 && b.numel() == n) {
    float va = pa[0];
    parallel_for(n, [&](int64_t s, int64_t e) {
      for (int64_t i = s; i < e; ++i) y[i] = f(va, pb[i]);
    }, kGrain);
  } else {
    // a and b seen over the result's four axes (stride 0 where one is stretched).
    const Layout<4> y_at = padded4(op, shape), a_at = broadcast4(op, a.shape(), shape), b_at = broadcast4(op, b.shape(), shape);
    const int64_t d1 = y_at.extent(1), d2 = y_at.extent(2), d3 = y_at.extent(3);
    const int64_t sa3 = a_at.stride(3), sb3 = b_at.stride(3);
    parallel_for(y_at.extent(0) * d1 * d2, [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        int64_t i2 = r % d2, i1 = (r / d2) % d1, i0 = r / (d2 * d1);
        const float* ra = pa + a_at.row({i0, i1, i2, 0}, d3);
        const float* rb = pb + b_at.row({i0, i1, i2, 0}, d3);
        float* ry = y + y_at.row({i0, i1, i2, 0}, d3);
        for (int64_t i3 = 0; i3 < d3; ++i3) ry[i3] = f(ra[i3 * sa3], rb[i3 * sb3]);
      }
    }, std::max<int64_t>(1, kGrain / std::max<int64_t>(1, d3)));
  }
  return out;
}

template <class F>
Tensor unary_values(const Tensor& x, F f) {
  Tensor out = Tensor::empty(x.shape());
  float* y = out.data();
  const float* px = x.data();
  parallel_for(x.numel(), [&](int64_t s, int64_t e) {
    for (int64_t i = s; i < e; ++i) y[i] = f(px[i]);
  }, kGrain);
  return out;
}

}  // namespace

Tensor add(const Tensor& a, const Tensor& b) {
  Tensor out = binary_values(a, b, "add", [](float u, float v) { return u + v; });
  Shape sa = a.shape(), sb = b.shape();
  return record(out, "add", {a, b}, [sa, sb](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? sum_to(g, sa) : Tensor(), needs[1] ? sum_to(g, sb) : Tensor()};
  });
}

Tensor sub(const Tensor& a, const Tensor& b) {
  Tensor out = binary_values(a, b, "sub", [](float u, float v) { return u - v; });
  Shape sa = a.shape(), sb = b.shape();
  return record(out, "sub", {a, b}, [sa, sb](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? sum_to(g, sa) : Tensor(), needs[1] ? neg(sum_to(g, sb)) : Tensor()};
  });
}

Tensor mul(const Tensor& a, const Tensor& b) {
  Tensor out = binary_values(a, b, "mul", [](float u, float v) { return u * v; });
  return record(out, "mul", {a, b}, [a, b](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? sum_to(mul(g, b), a.shape()) : Tensor(),
                               needs[1] ? sum_to(mul(g, a), b.shape()) : Tensor()};
  });
}

Tensor div(const Tensor& a, const Tensor& b) {
  Tensor out = binary_values(a, b, "div", [](float u, float v) { return u / v; });
  return record(out, "div", {a, b}, [a, b](const Tensor& g, const std::vector<bool>& needs) {
    Tensor gb = div(g, b);
    return std::vector<Tensor>{needs[0] ? sum_to(gb, a.shape()) : Tensor(),
                               needs[1] ? sum_to(neg(mul(gb, div(a, b))), b.shape()) : Tensor()};
  });
}

Tensor neg(const Tensor& x) { return mul_scalar(x, -1.0f); }

Tensor add_scalar(const Tensor& x, float s) {
  Tensor out = unary_values(x, [s](float v) { return v + s; });
  return record(out, "add_scalar", {x}, [](const Tensor& g, const std::vector<bool>&) { return std::vector<Tensor>{g}; });
}

Tensor mul_scalar(const Tensor& x, float s) {
  Tensor out = unary_values(x, [s](float v) { return v * s; });
  return record(out, "mul_scalar", {x},
                [s](const Tensor& g, const std::vector<bool>&) { return std::vector<Tensor>{mul_scalar(g, s)}; });
}

Tensor square(const Tensor& x) {
  Tensor out = unary_values(x, [](float v) { return v * v; });
  return record(out, "square", {x}, [x](const Tensor& g, const std::vector<bool>&) {
    return std::vector<Tensor>{mul(g, mul_scalar(x, 2.0f))};
  });
}

Tensor abs(const Tensor& x) {
  Tensor out = unary_values(x, [](float v) { return std::fabs(v); });
  return record(out, "abs", {x}, [x](const Tensor& g, const std::vector<bool>&) {
    // The sign is piecewise constant: no gradient flows through it (0 at the kink, like PyTorch).
    Tensor sign = unary_values(x, [](float v) { return static_cast<float>(v > 0.0f) - static_cast<float>(v < 0.0f); });
    return std::vector<Tensor>{mul(g, sign)};
  });
}

Tensor sqrt(const Tensor& x) {
  Tensor out = unary_values(x, [](float v) { return std::sqrt(v); });
  return record(out, "sqrt", {x}, [x](const Tensor& g, const std::vector<bool>&) {
    return std::vector<Tensor>{div(g, mul_scalar(sqrt(x), 2.0f))};
  });
}

Tensor pow(const Tensor& x, float p) {
  Tensor out = unary_values(x, [p](float v) { return std::pow(v, p); });
  return record(out, "pow", {x}, [x, p](const Tensor& g, const std::vector<bool>&) {
    if (p == 0.0f) return std::vector<Tensor>{mul_scalar(g, 0.0f)};
    return std::vector<Tensor>{mul(g, mul_scalar(pow(x, p - 1.0f), p))};
  });
}

Tensor exp(const Tensor& x) {
  Tensor out = unary_values(x, [](float v) { return std::exp(v); });
  return record(out, "exp", {x}, [x](const Tensor& g, const std::vector<bool>&) { return std::vector<Tensor>{mul(g, exp(x))}; });
}

Tensor log(const Tensor& x) {
  Tensor out = unary_values(x, [](float v) { return std::log(v); });
  return record(out, "log", {x}, [x](const Tensor& g, const std::vector<bool>&) { return std::vector<Tensor>{div(g, x)}; });
}

Tensor leaky_relu(const Tensor& x, float negative_slope) {
  float k = negative_slope;
  // Branch-free, so it vectorises (a data-dependent branch mispredicts half the time).
  Tensor out = unary_values(x, [k](float v) { return std::max(v, 0.0f) + k * std::min(v, 0.0f); });
  if (k >= 0.0f) {
    // The output keeps the input's signs, so the mask is read from it in one pass (leaky_relu_grad).
    Tensor y_values = out.detach();  // a view without history: the node does not own itself
    return record(out, "leaky_relu", {x}, [y_values, k](const Tensor& g, const std::vector<bool>&) {
      return std::vector<Tensor>{leaky_relu_grad(g, y_values, k)};
    });
  }
  return record(out, "leaky_relu", {x}, [x, k](const Tensor& g, const std::vector<bool>&) {
    Tensor slope = unary_values(x, [k](float v) { return k + (1.0f - k) * static_cast<float>(v > 0.0f); });  // constant: a.e. zero 2nd derivative
    return std::vector<Tensor>{mul(g, slope)};
  });
}

Tensor cross(const Tensor& a, const Tensor& b) {
  P2M_NN_CHECK(a.shape() == b.shape() && a.rank() >= 1 && a.dim(-1) == 3, "cross",
               "needs equal shapes ending in 3; found " + a.shape().str() + " and " + b.shape().str());
  Tensor out = Tensor::empty(a.shape());
  const float* u = a.data();
  const float* v = b.data();
  float* w = out.data();
  parallel_for(a.numel() / 3, [&](int64_t s, int64_t e) {
    for (int64_t i = s; i < e; ++i) {
      const float* p = u + 3 * i;
      const float* q = v + 3 * i;
      float* r = w + 3 * i;
      r[0] = p[1] * q[2] - p[2] * q[1];
      r[1] = p[2] * q[0] - p[0] * q[2];
      r[2] = p[0] * q[1] - p[1] * q[0];
    }
  }, kGrain);
  // d<g, a x b> = <b x g, da> + <g x a, db>.
  return record(out, "cross", {a, b}, [a, b](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? cross(b, g) : Tensor(), needs[1] ? cross(g, a) : Tensor()};
  });
}

}  // namespace p2m::nn

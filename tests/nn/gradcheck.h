// Finite-difference gradient checks for p2m_nn ops. The checked scalar is a random weighted sum of the
// outputs, evaluated in double from the float outputs; central differences with step h. Second order
// differentiates a random weighted sum of the first gradients (built with create_graph) and compares
// with central differences of the first gradients.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/rng.h"

namespace p2m::nn::test {

using Fn = std::function<Tensor(const std::vector<Tensor>&)>;

struct CheckOptions {
  float h = 1e-2f;
  double rtol = 2e-3, atol = 2e-4;
  bool second_order = true;
  int max_elements = 60;  // per input: checked elements (a fixed random subset beyond this)
  uint64_t seed = 7;
};

inline Tensor random_tensor(const Shape& s, Rng& rng, float lo = -1.0f, float hi = 1.0f) {
  Tensor t = Tensor::empty(s);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = rng.uniform(lo, hi);
  return t;
}

// Values in +-[lo, hi] with a random sign: away from the kink at 0 of abs / leaky_relu.
inline Tensor away_from_zero(const Shape& s, Rng& rng, float lo = 0.2f, float hi = 1.0f) {
  Tensor t = Tensor::empty(s);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = (rng.uniform() < 0.5f ? -1.0f : 1.0f) * rng.uniform(lo, hi);
  return t;
}

inline double dot(const Tensor& a, const Tensor& b) {
  double s = 0;
  for (int64_t i = 0; i < a.numel(); ++i) s += double(a.data()[i]) * b.data()[i];
  return s;
}

inline std::vector<int64_t> pick(int64_t n, int max, Rng& rng) {
  std::vector<int64_t> idx;
  if (n <= max) {
    for (int64_t i = 0; i < n; ++i) idx.push_back(i);
  } else {
    for (int i = 0; i < max; ++i) idx.push_back(rng.below(static_cast<uint32_t>(n)));
  }
  return idx;
}

inline bool close(double a, double n, const CheckOptions& o) { return std::fabs(a - n) <= o.atol + o.rtol * std::max(std::fabs(a), std::fabs(n)); }

inline std::vector<Tensor> leaves(const std::vector<Tensor>& xs) {
  std::vector<Tensor> out;
  for (const Tensor& x : xs) {
    Tensor c = x.clone();
    c.set_requires_grad(true);
    out.push_back(c);
  }
  return out;
}

// Central difference of `value` along element j of input i.
inline double numeric(const std::function<double(const std::vector<Tensor>&)>& value, std::vector<Tensor> xs, size_t i,
                      int64_t j, float h) {
  float keep = xs[i].data()[j];
  xs[i].data()[j] = keep + h;
  double up = value(xs);
  xs[i].data()[j] = keep - h;
  double down = value(xs);
  xs[i].data()[j] = keep;
  return (up - down) / (2.0 * double(h));
}

inline void check_gradients(const char* op, const Fn& f, const std::vector<Tensor>& inputs, CheckOptions o = {}) {
  Rng rng(o.seed, 11);
  std::vector<Tensor> xs = leaves(inputs);
  Tensor y0 = f(xs);
  Tensor w = random_tensor(y0.shape(), rng, -1.0f, 1.0f);
  auto first_value = [&](const std::vector<Tensor>& at) {
    NoGradGuard no_grad;
    return dot(f(at), w);
  };
  std::vector<Tensor> g = grad({y0}, xs, false, {w});
  int failures = 0;
  for (size_t i = 0; i < xs.size(); ++i)
    for (int64_t j : pick(xs[i].numel(), o.max_elements, rng)) {
      double n = numeric(first_value, xs, i, j, o.h), a = g[i].data()[j];
      if (!close(a, n, o) && failures++ < 5)
        FAIL_CHECK(std::string(op) << ": first order, input " << i << " " << xs[i].shape().str() << " element " << j << ": numeric "
                      << n << ", analytic " << a);
    }
  CHECK_MESSAGE(failures == 0, std::string(op) << ": " << failures << " first-order mismatches");
  if (!o.second_order) return;

  // G(x) = sum_i <v_i, dL/dx_i>; its gradient through the create_graph gradients vs differences of them.
  std::vector<Tensor> v;
  for (const Tensor& x : xs) v.push_back(random_tensor(x.shape(), rng));
  auto second_value = [&](const std::vector<Tensor>& at) {
    std::vector<Tensor> ls = leaves(at);
    std::vector<Tensor> gs = grad({f(ls)}, ls, false, {w});
    double s = 0;
    for (size_t i = 0; i < gs.size(); ++i) s += dot(gs[i], v[i]);
    return s;
  };
  Tensor y = f(xs);
  std::vector<Tensor> gs = grad({y}, xs, true, {w});
  Tensor total;
  for (size_t i = 0; i < gs.size(); ++i) {
    Tensor term = sum(mul(gs[i], v[i]));
    total = total.defined() ? add(total, term) : term;
  }
  std::vector<Tensor> g2;
  if (total.requires_grad()) {
    g2 = grad({total}, xs, false);
  } else {
    for (const Tensor& x : xs) g2.push_back(Tensor::zeros(x.shape()));  // gradients constant in x: G linear
  }
  failures = 0;
  for (size_t i = 0; i < xs.size(); ++i)
    for (int64_t j : pick(xs[i].numel(), o.max_elements, rng)) {
      double n = numeric(second_value, xs, i, j, o.h), a = g2[i].data()[j];
      if (!close(a, n, o) && failures++ < 5)
        FAIL_CHECK(std::string(op) << ": second order, input " << i << " " << xs[i].shape().str() << " element " << j << ": numeric "
                      << n << ", analytic " << a);
    }
  CHECK_MESSAGE(failures == 0, std::string(op) << ": " << failures << " second-order mismatches");
}

}  // namespace p2m::nn::test

// The fused ops against their unfused compositions, and finite-difference gradient checks (first and
// second order: the pose discriminator runs them under the gradient penalty's double backward).
#include <doctest/doctest.h>

#include <cmath>

#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "tests/nn/gradcheck.h"

namespace p2m::nn {
namespace {

using test::away_from_zero;
using test::check_gradients;
using test::leaves;
using test::random_tensor;
using V = std::vector<Tensor>;

double max_abs_diff(const Tensor& a, const Tensor& b) {
  REQUIRE(a.shape() == b.shape());
  double m = 0;
  for (int64_t i = 0; i < a.numel(); ++i) m = std::max(m, std::fabs(double(a.data()[i]) - b.data()[i]));
  return m;
}

TEST_CASE("linear_leaky_relu equals leaky_relu of linear, values and gradients") {
  Rng r(31);
  Tensor x = random_tensor({37, 9}, r), w = random_tensor({5, 9}, r), b = random_tensor({5}, r);
  Tensor g = random_tensor({37, 5}, r);
  V fused = leaves({x, w, b}), plain = leaves({x, w, b});
  Tensor yf = linear_leaky_relu(fused[0], fused[1], fused[2], 0.2f);
  Tensor yp = leaky_relu(linear(plain[0], plain[1], plain[2]), 0.2f);
  CHECK(max_abs_diff(yf, yp) < 1e-6);
  V gf = grad({yf}, fused, false, {g}), gp = grad({yp}, plain, false, {g});
  for (int i = 0; i < 3; ++i) CHECK(max_abs_diff(gf[i], gp[i]) < 1e-5);
}

TEST_CASE("linear_leaky_relu on a product large enough to split across threads matches one thread") {
  Rng r(32);
  Tensor x = random_tensor({300, 64}, r), w = random_tensor({64, 64}, r), b = random_tensor({64}, r);
  set_num_threads(1);
  Tensor one = linear_leaky_relu(x, w, b, 0.2f);
  set_num_threads(2);
  Tensor two = linear_leaky_relu(x, w, b, 0.2f);
  set_num_threads(1);
  CHECK(max_abs_diff(one, two) < 1e-5);
  CHECK(max_abs_diff(one, leaky_relu(linear(x, w, b), 0.2f)) < 1e-5);
}

TEST_CASE("linear_leaky_relu's bias gradient over many row blocks equals the column sums, at any thread count") {
  // 1000 rows: several of the fused pass's row blocks and a partial last one.
  Rng r(34);
  Tensor x = random_tensor({1000, 7}, r), w = random_tensor({11, 7}, r), b = random_tensor({11}, r);
  Tensor g = random_tensor({1000, 11}, r);
  auto bias_grad = [&] {
    V p = leaves({x, w, b});
    return grad({linear_leaky_relu(p[0], p[1], p[2], 0.2f)}, p, false, {g})[2];
  };
  Tensor y = leaky_relu(linear(x, w, b), 0.2f);
  std::vector<double> want(11, 0.0);
  for (int i = 0; i < 1000; ++i)
    for (int j = 0; j < 11; ++j) want[j] += g.data()[i * 11 + j] * (y.data()[i * 11 + j] > 0 ? 1.0 : 0.2);
  set_num_threads(1);
  Tensor one = bias_grad();
  set_num_threads(2);
  Tensor two = bias_grad();
  set_num_threads(1);
  CHECK(one.to_vector() == two.to_vector());
  for (int j = 0; j < 11; ++j) CHECK(one.data()[j] == doctest::Approx(want[j]).epsilon(1e-5));
}

TEST_CASE("grad: linear_leaky_relu with pre-activations away from the kink") {
  Rng r(33);
  // Small weights and biases of magnitude >= 0.5 keep |x W^T + b| >= 0.25: no finite difference crosses 0.
  check_gradients("linear_leaky_relu", [](const V& v) { return linear_leaky_relu(v[0], v[1], v[2], 0.2f); },
                  {random_tensor({6, 5}, r), random_tensor({4, 5}, r, -0.05f, 0.05f), away_from_zero({4}, r, 0.5f, 1.0f)});
}

TEST_CASE("grad: two stacked linear_leaky_relu layers (mixed second derivatives across layers)") {
  Rng r(34);
  check_gradients("linear_leaky_relu x2",
                  [](const V& v) { return linear_leaky_relu(linear_leaky_relu(v[0], v[1], v[2], 0.2f), v[3], v[4], 0.2f); },
                  {random_tensor({5, 4}, r), random_tensor({3, 4}, r, -0.05f, 0.05f), away_from_zero({3}, r, 0.5f, 1.0f),
                   random_tensor({2, 3}, r, -0.05f, 0.05f), away_from_zero({2}, r, 0.5f, 1.0f)});
}

TEST_CASE("leaky_relu_grad scales by 1 where the output is positive and by the slope elsewhere") {
  Tensor g = Tensor::from({4}, {1.0f, 2.0f, -3.0f, 4.0f});
  Tensor y = Tensor::from({4}, {0.5f, -0.1f, 2.0f, 0.0f});
  CHECK(leaky_relu_grad(g, y, 0.2f).to_vector() == std::vector<float>{1.0f, 0.4f, -3.0f, 0.8f});
}

TEST_CASE("grad: leaky_relu_grad is linear in the gradient") {
  Rng r(35);
  Tensor y = away_from_zero({3, 6}, r);
  check_gradients("leaky_relu_grad", [y](const V& v) { return leaky_relu_grad(v[0], y, 0.2f); }, {random_tensor({3, 6}, r)});
}

TEST_CASE("group_dot equals the broadcast multiply and sum it replaces") {
  Rng r(36);
  Tensor rows = random_tensor({7, 3, 5}, r), w = random_tensor({3, 5}, r);
  CHECK(max_abs_diff(group_dot(rows, w), sum(mul(rows, w), 2)) < 1e-6);
  Tensor s = random_tensor({7, 3}, r);
  CHECK(max_abs_diff(group_scale(s, w), mul(reshape(s, {7, 3, 1}), w)) < 1e-6);
  CHECK(max_abs_diff(group_dot_weight_grad(s, rows), sum(mul(reshape(s, {7, 3, 1}), rows), 0)) < 1e-5);
}

TEST_CASE("grad: group_dot") {
  Rng r(37);
  check_gradients("group_dot", [](const V& v) { return group_dot(v[0], v[1]); }, {random_tensor({4, 3, 5}, r), random_tensor({3, 5}, r)});
}

TEST_CASE("grad: group_scale") {
  Rng r(38);
  check_gradients("group_scale", [](const V& v) { return group_scale(v[0], v[1]); }, {random_tensor({4, 3}, r), random_tensor({3, 5}, r)});
}

TEST_CASE("grad: group_dot_weight_grad") {
  Rng r(39);
  check_gradients("group_dot_weight_grad", [](const V& v) { return group_dot_weight_grad(v[0], v[1]); },
                  {random_tensor({4, 3}, r), random_tensor({4, 3, 5}, r)});
}

TEST_CASE("grad: group_dot heads on leaky features (the pose discriminator's per-joint score)") {
  Rng r(40);
  check_gradients("group_dot(linear_leaky_relu)",
                  [](const V& v) { return group_dot(reshape(linear_leaky_relu(v[0], v[1], v[2], 0.2f), {3, 2, 4}), v[3]); },
                  {random_tensor({6, 3}, r), random_tensor({4, 3}, r, -0.05f, 0.05f), away_from_zero({4}, r, 0.5f, 1.0f),
                   random_tensor({2, 4}, r)});
}

}  // namespace
}  // namespace p2m::nn

namespace p2m::nn {
namespace {

// Many rows times a small right operand takes the tile-kernel path (output width a whole number of tiles).
TEST_CASE("matmul_2d with a small right operand equals the definition, both layouts of b") {
  Rng r(41);
  for (int m : {32, 64, 128})
    for (bool trans_b : {false, true}) {
      const int n = 37, k = 7;
      Tensor a = random_tensor({n, k}, r);
      Tensor b = trans_b ? random_tensor({m, k}, r) : random_tensor({k, m}, r);
      Tensor y = matmul_2d(a, b, false, trans_b);
      REQUIRE(y.shape() == Shape{n, m});
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) {
          double want = 0;
          for (int p = 0; p < k; ++p) want += double(a.data()[i * k + p]) * b.data()[trans_b ? j * k + p : p * m + j];
          REQUIRE(y.data()[i * m + j] == doctest::Approx(want).epsilon(1e-5));
        }
    }
}

TEST_CASE("grad: matmul_2d with a small right operand (tile-kernel path)") {
  Rng r(42);
  check_gradients("matmul_2d small", [](const V& v) { return matmul_2d(v[0], v[1], false, true); },
                  {random_tensor({5, 3}, r), random_tensor({32, 3}, r)});
}

TEST_CASE("grad: linear_leaky_relu on the tile-kernel path (32 outputs)") {
  Rng r(43);
  check_gradients("linear_leaky_relu 32", [](const V& v) { return linear_leaky_relu(v[0], v[1], v[2], 0.2f); },
                  {random_tensor({6, 4}, r), random_tensor({32, 4}, r, -0.05f, 0.05f), away_from_zero({32}, r, 0.5f, 1.0f)});
}

TEST_CASE("small-operand products do not depend on the thread count") {
  Rng r(44);
  Tensor a = random_tensor({4000, 64}, r), b = random_tensor({64, 64}, r);
  set_num_threads(1);
  std::vector<float> one = matmul_2d(a, b, false, true).to_vector();
  set_num_threads(2);
  std::vector<float> two = matmul_2d(a, b, false, true).to_vector();
  set_num_threads(1);
  CHECK(one == two);
}

}  // namespace
}  // namespace p2m::nn

namespace p2m::nn {
namespace {

// a^T b over many rows into a narrow result (weight gradients) takes the register-tile path; so does
// the narrow-first case (a 6-wide input), computed as b^T a and transposed.
TEST_CASE("matmul_2d of a transposed tall operand equals the definition, wide and narrow results") {
  Rng r(45);
  struct Case { int rows, n, m; };
  for (Case c : {Case{2048, 64, 64}, Case{2100, 13, 16}, Case{3000, 7, 48}, Case{2050, 64, 6}, Case{2048, 1, 32}}) {
    CAPTURE(c.rows);
    CAPTURE(c.n);
    CAPTURE(c.m);
    Tensor a = random_tensor({c.rows, c.n}, r), b = random_tensor({c.rows, c.m}, r);
    Tensor y = matmul_2d(a, b, true, false);
    REQUIRE(y.shape() == Shape{c.n, c.m});
    double worst = 0;
    for (int i = 0; i < c.n; ++i)
      for (int j = 0; j < c.m; ++j) {
        double want = 0, scale = 0;
        for (int p = 0; p < c.rows; ++p) {
          const double t = double(a.data()[p * c.n + i]) * b.data()[p * c.m + j];
          want += t;
          scale += std::fabs(t);
        }
        worst = std::max(worst, std::fabs(y.data()[i * c.m + j] - want) / scale);
      }
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("tall transposed products do not depend on the thread count") {
  Rng r(46);
  Tensor a = random_tensor({5000, 64}, r), b = random_tensor({5000, 64}, r), c = random_tensor({5000, 6}, r);
  set_num_threads(1);
  std::vector<float> one = matmul_2d(a, b, true, false).to_vector(), one_narrow = matmul_2d(a, c, true, false).to_vector();
  set_num_threads(2);
  std::vector<float> two = matmul_2d(a, b, true, false).to_vector(), two_narrow = matmul_2d(a, c, true, false).to_vector();
  set_num_threads(1);
  CHECK(one == two);
  CHECK(one_narrow == two_narrow);
}

}  // namespace
}  // namespace p2m::nn

namespace p2m::nn {
namespace {

// A deep product (k beyond one cached panel) is taken in panels whose partial tiles are added in order.
TEST_CASE("matmul_2d with a deep small right operand equals the definition and ignores the thread count") {
  Rng r(47);
  const int n = 45, k = 700, m = 64;
  Tensor a = random_tensor({n, k}, r), b = random_tensor({k, m}, r), bt = random_tensor({m, k}, r);
  set_num_threads(1);
  std::vector<float> one = matmul_2d(a, b, false, false).to_vector();
  std::vector<float> one_t = matmul_2d(a, bt, false, true).to_vector();
  set_num_threads(2);
  std::vector<float> two = matmul_2d(a, b, false, false).to_vector();
  std::vector<float> two_t = matmul_2d(a, bt, false, true).to_vector();
  set_num_threads(1);
  CHECK(one == two);
  CHECK(one_t == two_t);
  double worst = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      double want = 0, want_t = 0, scale = 0, scale_t = 0;
      for (int p = 0; p < k; ++p) {
        want += double(a.data()[i * k + p]) * b.data()[p * m + j];
        scale += std::fabs(double(a.data()[i * k + p]) * b.data()[p * m + j]);
        want_t += double(a.data()[i * k + p]) * bt.data()[j * k + p];
        scale_t += std::fabs(double(a.data()[i * k + p]) * bt.data()[j * k + p]);
      }
      worst = std::max(worst, std::fabs(one[i * m + j] - want) / scale);
      worst = std::max(worst, std::fabs(one_t[i * m + j] - want_t) / scale_t);
    }
  CHECK(worst < 1e-6);
}

}  // namespace
}  // namespace p2m::nn

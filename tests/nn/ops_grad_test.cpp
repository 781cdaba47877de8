// Gradient checks, first and second order, for every elementwise, reduction, shape and product op.
#include <doctest/doctest.h>

#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "tests/nn/gradcheck.h"

namespace p2m::nn {
namespace {

using test::away_from_zero;
using test::check_gradients;
using test::random_tensor;
using V = std::vector<Tensor>;

TEST_CASE("grad: add with broadcasting") {
  Rng r(1);
  check_gradients("add", [](const V& x) { return add(x[0], x[1]); }, {random_tensor({2, 3, 4}, r), random_tensor({3, 1}, r)});
}

TEST_CASE("grad: sub with broadcasting") {
  Rng r(2);
  check_gradients("sub", [](const V& x) { return sub(x[0], x[1]); }, {random_tensor({4}, r), random_tensor({2, 3, 4}, r)});
}

TEST_CASE("grad: mul with broadcasting (mixed second derivatives)") {
  Rng r(3);
  check_gradients("mul", [](const V& x) { return mul(x[0], x[1]); }, {random_tensor({2, 3, 4}, r), random_tensor({1, 3, 1}, r)});
}

TEST_CASE("grad: div") {
  Rng r(4);
  check_gradients("div", [](const V& x) { return div(x[0], x[1]); },
                  {random_tensor({3, 4}, r), random_tensor({3, 4}, r, 0.8f, 1.6f)});
}

TEST_CASE("grad: scalar add and multiply, neg") {
  Rng r(5);
  check_gradients("scalar", [](const V& x) { return neg(add_scalar(mul_scalar(x[0], 2.5f), 0.3f)); }, {random_tensor({5}, r)});
}

TEST_CASE("grad: square") {
  Rng r(6);
  check_gradients("square", [](const V& x) { return square(x[0]); }, {random_tensor({3, 5}, r)});
}

TEST_CASE("grad: abs away from the kink") {
  Rng r(7);
  check_gradients("abs", [](const V& x) { return abs(x[0]); }, {away_from_zero({4, 4}, r)});
}

TEST_CASE("grad: sqrt") {
  Rng r(8);
  check_gradients("sqrt", [](const V& x) { return sqrt(x[0]); }, {random_tensor({10}, r, 0.5f, 2.0f)});
}

TEST_CASE("grad: pow with a fractional exponent") {
  Rng r(9);
  check_gradients("pow", [](const V& x) { return pow(x[0], 2.5f); }, {random_tensor({10}, r, 0.5f, 1.5f)});
}

TEST_CASE("grad: exp and log") {
  Rng r(10);
  check_gradients("exp", [](const V& x) { return exp(x[0]); }, {random_tensor({8}, r)});
  check_gradients("log", [](const V& x) { return log(x[0]); }, {random_tensor({8}, r, 0.5f, 2.0f)});
}

TEST_CASE("grad: leaky_relu away from the kink") {
  Rng r(11);
  check_gradients("leaky_relu", [](const V& x) { return leaky_relu(x[0], 0.2f); }, {away_from_zero({3, 7}, r)});
}

TEST_CASE("grad: sum and mean over all elements") {
  Rng r(12);
  check_gradients("sum", [](const V& x) { return sum(x[0]); }, {random_tensor({2, 3, 4}, r)});
  check_gradients("mean", [](const V& x) { return mean(x[0]); }, {random_tensor({2, 3, 4}, r)});
}

TEST_CASE("grad: sum and mean over one axis") {
  Rng r(13);
  check_gradients("sum axis", [](const V& x) { return sum(x[0], 1); }, {random_tensor({2, 3, 4}, r)});
  check_gradients("mean axis keepdim", [](const V& x) { return mean(x[0], -1, true); }, {random_tensor({2, 3, 4}, r)});
}

TEST_CASE("grad: sum_to and expand") {
  Rng r(14);
  check_gradients("sum_to", [](const V& x) { return sum_to(x[0], Shape{3, 1}); }, {random_tensor({2, 3, 4}, r)});
  check_gradients("expand", [](const V& x) { return expand(x[0], Shape{2, 3, 4}); }, {random_tensor({3, 1}, r)});
}

TEST_CASE("grad: norm (nonlinear, second order)") {
  Rng r(15);
  check_gradients("norm", [](const V& x) { return norm(x[0], 1, false, 1e-6f); }, {random_tensor({4, 3}, r)});
}

TEST_CASE("grad: normalize") {
  Rng r(16);
  check_gradients("normalize", [](const V& x) { return normalize(x[0], -1); }, {random_tensor({4, 3}, r, 0.3f, 1.0f)});
}

TEST_CASE("grad: reshape") {
  Rng r(17);
  check_gradients("reshape", [](const V& x) { return mul(reshape(x[0], Shape{4, -1}), reshape(x[0], Shape{4, 6})); },
                  {random_tensor({2, 3, 4}, r)});
}

TEST_CASE("grad: permute and transpose") {
  Rng r(18);
  check_gradients("permute", [](const V& x) { return permute(x[0], {2, 0, 3, 1}); }, {random_tensor({2, 3, 4, 2}, r)});
  check_gradients("transpose", [](const V& x) { return square(transpose(x[0], 0, 1)); }, {random_tensor({3, 4}, r)});
}

TEST_CASE("grad: slice") {
  Rng r(19);
  check_gradients("slice", [](const V& x) { return square(slice(x[0], 1, 1, 3)); }, {random_tensor({2, 4, 3}, r)});
}

TEST_CASE("grad: concat and stack") {
  Rng r(20);
  check_gradients("concat", [](const V& x) { return mul(concat({x[0], x[1]}, 1), concat({x[1], x[0]}, 1)); },
                  {random_tensor({2, 3}, r), random_tensor({2, 3}, r)});
  check_gradients("stack", [](const V& x) { return square(stack({x[0], x[1]}, 1)); }, {random_tensor({2, 3}, r), random_tensor({2, 3}, r)});
}

TEST_CASE("grad: index_select with repeated indices") {
  Rng r(21);
  check_gradients("index_select", [](const V& x) { return square(index_select(x[0], 1, {2, 0, 2, 3})); }, {random_tensor({2, 4, 2}, r)});
}

TEST_CASE("grad: cumsum over time") {
  Rng r(22);
  check_gradients("cumsum", [](const V& x) { return square(cumsum(x[0], 1)); }, {random_tensor({2, 6, 3}, r)});
}

TEST_CASE("grad: reflect padding") {
  Rng r(23);
  check_gradients("pad_reflect", [](const V& x) { return square(pad_reflect(x[0], 3)); }, {random_tensor({2, 2, 5}, r)});
}

TEST_CASE("grad: linear x2 upsampling") {
  Rng r(24);
  check_gradients("upsample2_linear", [](const V& x) { return square(upsample2_linear(x[0])); }, {random_tensor({2, 3, 5}, r)});
}

TEST_CASE("grad: matmul 2-D") {
  Rng r(25);
  check_gradients("matmul", [](const V& x) { return matmul(x[0], x[1]); }, {random_tensor({3, 4}, r), random_tensor({4, 5}, r)});
}

TEST_CASE("grad: matmul_2d with every transpose combination") {
  Rng r(30);
  for (int ta = 0; ta < 2; ++ta)
    for (int tb = 0; tb < 2; ++tb) {
      Shape sa = ta ? Shape{4, 3} : Shape{3, 4}, sb = tb ? Shape{5, 4} : Shape{4, 5};
      check_gradients("matmul_2d", [ta, tb](const V& x) { return matmul_2d(x[0], x[1], ta, tb); },
                      {random_tensor(sa, r), random_tensor(sb, r)});
    }
}

TEST_CASE("matmul_2d transposes agree with explicit transposes") {
  Rng r(31);
  Tensor a = random_tensor({70, 48}, r), b = random_tensor({90, 48}, r);  // large enough for the threaded path
  Tensor want = matmul(a, transpose(b, 0, 1));
  set_num_threads(2);
  Tensor got = matmul_2d(a, b, false, true);
  set_num_threads(1);
  for (int64_t i = 0; i < want.numel(); ++i) REQUIRE(got.data()[i] == doctest::Approx(want.data()[i]).epsilon(1e-5));
  Tensor got_t = matmul_2d(b, a, false, true);  // (a b^T)^T = b a^T
  for (int i = 0; i < 70; ++i)
    for (int j = 0; j < 90; ++j) REQUIRE(got_t.data()[j * 70 + i] == doctest::Approx(want.data()[i * 90 + j]).epsilon(1e-5));
}

TEST_CASE("grad: batched 3x3 matmul (forward kinematics)") {
  Rng r(26);
  check_gradients("bmm", [](const V& x) { return matmul(x[0], x[1]); }, {random_tensor({2, 3, 3, 3}, r), random_tensor({2, 3, 3, 3}, r)});
}

TEST_CASE("grad: batched matmul with a shared right operand") {
  Rng r(27);
  check_gradients("matmul shared", [](const V& x) { return matmul(x[0], x[1]); }, {random_tensor({2, 3, 3, 3}, r), random_tensor({3, 1}, r)});
}

TEST_CASE("grad: linear layer") {
  Rng r(28);
  check_gradients("linear", [](const V& x) { return linear(x[0], x[1], x[2]); },
                  {random_tensor({5, 4}, r), random_tensor({3, 4}, r), random_tensor({3}, r)});
}

TEST_CASE("grad: cross product") {
  Rng r(29);
  check_gradients("cross", [](const V& x) { return cross(x[0], x[1]); }, {random_tensor({4, 3}, r), random_tensor({4, 3}, r)});
}

}  // namespace
}  // namespace p2m::nn

// Tensors and the tape: values of broadcasting ops, views, no-grad mode, gradient accumulation, and the
// abort messages of shape mismatches (run in a forked child).
#include <doctest/doctest.h>

#include <string>

#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "tests/nn/abort_message.h"

namespace p2m::nn {
namespace {

using test::abort_message;

TEST_CASE("broadcast add of a row and a column") {
  Tensor a = Tensor::from({2, 1}, {10, 20});
  Tensor b = Tensor::from({3}, {1, 2, 3});
  Tensor y = add(a, b);
  REQUIRE(y.shape() == Shape{2, 3});
  CHECK(y.to_vector() == std::vector<float>{11, 12, 13, 21, 22, 23});
}

TEST_CASE("sum over an axis and sum_to reduce as by hand") {
  Tensor x = Tensor::from({2, 3}, {1, 2, 3, 4, 5, 6});
  CHECK(sum(x, 0).to_vector() == std::vector<float>{5, 7, 9});
  CHECK(sum(x, 1).to_vector() == std::vector<float>{6, 15});
  CHECK(sum_to(x, Shape{3}).to_vector() == std::vector<float>{5, 7, 9});
  CHECK(mean(x).item() == doctest::Approx(3.5));
}

TEST_CASE("permute, slice, concat, index_select and cumsum move data as documented") {
  Tensor x = Tensor::from({2, 3}, {1, 2, 3, 4, 5, 6});
  CHECK(transpose(x, 0, 1).to_vector() == std::vector<float>{1, 4, 2, 5, 3, 6});
  CHECK(slice(x, 1, 1, 3).to_vector() == std::vector<float>{2, 3, 5, 6});
  CHECK(concat({x, x}, 0).shape() == Shape{4, 3});
  CHECK(index_select(x, 1, {2, 0}).to_vector() == std::vector<float>{3, 1, 6, 4});
  CHECK(cumsum(x, 1).to_vector() == std::vector<float>{1, 3, 6, 4, 9, 15});
}

TEST_CASE("reflect padding and linear upsampling match PyTorch's definitions") {
  Tensor x = Tensor::from({1, 4}, {1, 2, 3, 4});
  CHECK(pad_reflect(x, 2).to_vector() == std::vector<float>{3, 2, 1, 2, 3, 4, 3, 2});
  // F.interpolate(scale_factor=2, mode='linear', align_corners=False) on [1, 2, 3, 4].
  CHECK(upsample2_linear(x).to_vector() == std::vector<float>{1, 1.25f, 1.75f, 2.25f, 2.75f, 3.25f, 3.75f, 4});
}

TEST_CASE("batched 3x3 products and the cross product") {
  Tensor r = Tensor::from({1, 3, 3}, {0, -1, 0, 1, 0, 0, 0, 0, 1});  // 90 degrees about z
  Tensor v = Tensor::from({1, 3, 1}, {1, 0, 0});
  CHECK(matmul(r, v).to_vector() == std::vector<float>{0, 1, 0});
  Tensor ex = Tensor::from({1, 3}, {1, 0, 0}), ey = Tensor::from({1, 3}, {0, 1, 0});
  CHECK(cross(ex, ey).to_vector() == std::vector<float>{0, 0, 1});
}

TEST_CASE("reshape shares data but clone does not") {
  Tensor x = Tensor::from({2, 2}, {1, 2, 3, 4});
  Tensor v = reshape(x, Shape{4});
  Tensor c = x.clone();
  x.data()[0] = 9;
  CHECK(v.data()[0] == 9);
  CHECK(c.data()[0] == 1);
}

TEST_CASE("no-grad mode records nothing") {
  Tensor x = Tensor::from({2}, {1, 2});
  x.set_requires_grad(true);
  Tensor y;
  {
    NoGradGuard guard;
    y = mul(x, x);
  }
  CHECK_FALSE(y.requires_grad());
  CHECK(mul(x, x).requires_grad());
}

TEST_CASE("backward adds into leaf gradients, twice gives double") {
  Tensor x = Tensor::from({2}, {1, 3});
  x.set_requires_grad(true);
  sum(square(x)).backward();
  CHECK(x.grad().to_vector() == std::vector<float>{2, 6});
  sum(square(x)).backward();
  CHECK(x.grad().to_vector() == std::vector<float>{4, 12});
  x.zero_grad();
  CHECK(x.grad().to_vector() == std::vector<float>{0, 0});
}

TEST_CASE("a tensor used twice gets both contributions") {
  Tensor x = Tensor::scalar(3);
  x.set_requires_grad(true);
  Tensor y = add(mul(x, x), mul_scalar(x, 5));  // 2x + 5 = 11
  CHECK(grad({y}, {x})[0].item() == doctest::Approx(11));
}

TEST_CASE("grad returns zeros for an input the output does not depend on") {
  Tensor x = Tensor::scalar(2), z = Tensor::from({2}, {1, 1});
  x.set_requires_grad(true);
  z.set_requires_grad(true);
  auto g = grad({square(x)}, {x, z});
  CHECK(g[0].item() == doctest::Approx(4));
  CHECK(g[1].to_vector() == std::vector<float>{0, 0});
}

TEST_CASE("double backward: d/dx of (d/dx x^3) = 6x") {
  Tensor x = Tensor::scalar(2);
  x.set_requires_grad(true);
  Tensor g = grad({pow(x, 3.0f)}, {x}, true)[0];  // 3x^2 = 12
  CHECK(g.item() == doctest::Approx(12));
  CHECK(g.requires_grad());
  CHECK(grad({g}, {x})[0].item() == doctest::Approx(12));  // 6x
}

TEST_CASE("a shape mismatch aborts naming the op and both shapes") {
  set_num_threads(1);
  std::string msg = abort_message([] { add(Tensor::zeros({2, 3}), Tensor::zeros({4})); });
  CHECK(msg.find("add") != std::string::npos);
  CHECK(msg.find("[2, 3]") != std::string::npos);
  CHECK(msg.find("[4]") != std::string::npos);
  std::string mm = abort_message([] { matmul(Tensor::zeros({2, 3}), Tensor::zeros({2, 3})); });
  CHECK(mm.find("matmul: inner dimensions differ: [2, 3] x [2, 3]") != std::string::npos);
}

TEST_CASE("thread count is validated") {
  std::string msg = abort_message([] { set_num_threads(0); });
  CHECK(msg.find("set_num_threads") != std::string::npos);
}

}  // namespace
}  // namespace p2m::nn

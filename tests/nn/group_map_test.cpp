// Skeleton pool / unpool as fixed group maps: values by hand, gradient checks, and the 6D -> rotation
// composite used by differentiable forward kinematics.
#include <doctest/doctest.h>

#include "retarget/nn/group_map.h"
#include "tests/nn/gradcheck.h"

namespace p2m::nn {
namespace {

using test::check_gradients;
using test::random_tensor;
using V = std::vector<Tensor>;

TEST_CASE("mean pooling averages member groups and unpooling copies back") {
  // 3 groups of 2 channels, T = 1: groups {0, 1} and {2}.
  auto pool = GroupMapPlan::mean_pool(3, 2, {{0, 1}, {2}});
  Tensor x = Tensor::from({1, 6, 1}, {1, 2, 3, 4, 5, 6});
  Tensor y = group_map(x, pool);
  CHECK(y.to_vector() == std::vector<float>{2, 3, 5, 6});
  auto unpool = GroupMapPlan::copy_unpool(3, 2, {{0, 1}, {2}});
  CHECK(group_map(y, unpool).to_vector() == std::vector<float>{2, 3, 2, 3, 5, 6});
}

TEST_CASE("grad: skeleton pooling") {
  auto pool = GroupMapPlan::mean_pool(4, 3, {{0, 1}, {2}, {3, 1}});
  Rng r(1);
  check_gradients("group_map pool", [pool](const V& x) { return square(group_map(x[0], pool)); }, {random_tensor({2, 12, 5}, r)});
}

TEST_CASE("grad: skeleton unpooling") {
  auto unpool = GroupMapPlan::copy_unpool(4, 3, {{0, 1}, {2, 3}});
  Rng r(2);
  check_gradients("group_map unpool", [unpool](const V& x) { return square(group_map(x[0], unpool)); }, {random_tensor({2, 6, 5}, r)});
}

// Gram-Schmidt 6D -> rows b1, b2, b3, then a chain of two rotations applied to an offset.
Tensor sixd_chain(const Tensor& d6, const Tensor& offset) {
  Tensor a1 = slice(d6, -1, 0, 3), a2 = slice(d6, -1, 3, 6);
  Tensor b1 = normalize(a1, -1);
  Tensor b2 = normalize(sub(a2, mul(sum(mul(b1, a2), -1, true), b1)), -1);
  Tensor b3 = cross(b1, b2);
  Tensor m = stack({b1, b2, b3}, -2);  // [N, 3, 3]
  Tensor first = slice(m, 0, 0, 1), second = slice(m, 0, 1, 2);
  return matmul(matmul(first, second), offset);
}

TEST_CASE("grad: 6D to rotation and a forward-kinematics product") {
  Rng r(3);
  Tensor d6 = Tensor::from({2, 6}, {1.0f, 0.2f, -0.1f, 0.1f, 0.9f, 0.3f, 0.8f, -0.3f, 0.2f, 0.2f, 1.1f, -0.4f});
  check_gradients("sixd_chain", [](const V& x) { return sixd_chain(x[0], x[1]); }, {d6, random_tensor({3, 1}, r)});
}

}  // namespace
}  // namespace p2m::nn

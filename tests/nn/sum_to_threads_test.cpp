// sum_to split across threads along its last kept axis (a bias gradient: [N, C] -> [C]) must sum
// each output exactly once, and give the same bits as one thread.
#include <doctest/doctest.h>

#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"

using namespace p2m::nn;

TEST_CASE("sum_to over the rows of a large [N, C] gives exact column sums on 1 and 2 threads") {
  const int n = 4096, c = 64;  // large enough that the reduction is split across threads
  std::vector<float> v(static_cast<size_t>(n) * c);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < c; ++j) v[static_cast<size_t>(i) * c + j] = static_cast<float>(j + 1);  // column j sums to n (j + 1)
  const Tensor x = Tensor::from(Shape{n, c}, v);
  std::vector<float> one, two;
  set_num_threads(1);
  one = sum_to(x, Shape{c}).to_vector();
  set_num_threads(2);
  two = sum_to(x, Shape{c}).to_vector();
  set_num_threads(1);
  for (int j = 0; j < c; ++j) {
    CHECK(one[j] == static_cast<float>(n * (j + 1)));
    CHECK(two[j] == static_cast<float>(n * (j + 1)));
  }
}

// Layouts (retarget/nn/layout.h): offsets as the spelled-out strides give them, and the checked form's
// abort naming the buffer, the index and the extents (whatever P2M_NN_CHECK_LAYOUTS is in this build).
#include <doctest/doctest.h>

#include <string>

#include "retarget/nn/layout.h"
#include "tests/nn/abort_message.h"

namespace p2m::nn {
namespace {

using test::abort_message;

TEST_CASE("a row-major layout gives the offsets of the spelled-out strides") {
  const int B = 3, C = 5, T = 7;
  auto x = Layout<3, true>::row_major("x [B, C, T]", B, C, T);
  CHECK(x.size() == B * C * T);
  CHECK(x.stride(0) == C * T);
  CHECK(x.stride(1) == T);
  CHECK(x.stride(2) == 1);
  bool all = true;
  for (int b = 0; b < B; ++b)
    for (int c = 0; c < C; ++c)
      for (int t = 0; t < T; ++t) all = all && x.at(b, c, t) == (b * C + c) * T + t;
  CHECK(all);
  CHECK(x.row({2, 4, 0}, T) == x.at(2, 4, 0));
  CHECK(x.row({2, 4, T}, 0) == (2 * C + 4) * T + T);  // an empty run may start one past the end
}

TEST_CASE("a strided layout with a zero stride repeats its axis") {
  auto bias = Layout<2, true>::strided("bias over [N, C]", {4, 3}, {0, 1});
  CHECK(bias.at(0, 2) == 2);
  CHECK(bias.at(3, 2) == 2);
}

TEST_CASE("a checked layout aborts naming the buffer, the index and the extents") {
  auto x = Layout<3, true>::row_major("x [B, C, T]", 2, 3, 4);
  const std::string one = abort_message([&] { (void)x.at(1, 3, 0); });
  CHECK(one.find("p2m::nn::x [B, C, T]: index [1, 3, 0] outside extents [2, 3, 4]") != std::string::npos);
  CHECK(abort_message([&] { (void)x.at(0, 0, -1); }).find("index [0, 0, -1]") != std::string::npos);
  const std::string run = abort_message([&] { (void)x.row({1, 2, 1}, 4); });
  CHECK(run.find("index [1, 2, 1] counting [1, 1, 4] outside extents [2, 3, 4]") != std::string::npos);
  CHECK(abort_message([&] { (void)x.row({1, 2, 0}, 4); }).empty());  // the whole last row fits
  const std::string box = abort_message([&] { (void)x.block({1, 1, 0}, {1, 3, 2}); });
  CHECK(box.find("index [1, 1, 0] counting [1, 3, 2] outside extents [2, 3, 4]") != std::string::npos);
  CHECK(abort_message([&] { (void)x.block({0, 1, 2}, {2, 2, 2}); }).empty());
}

TEST_CASE("an unchecked layout computes the offset and never aborts") {
  auto x = Layout<2, false>::row_major("x [N, F]", 2, 3);
  CHECK(x.at(2, 1) == 7);  // one row past the end: only the checked form refuses it
}

}  // namespace
}  // namespace p2m::nn

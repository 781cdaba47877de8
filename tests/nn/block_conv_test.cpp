// Block-masked conv1d: oracle against a dense conv with a masked weight, gradient checks of the conv,
// its transposed (input-gradient) and weight-gradient forms, and PyTorch's Conv1d semantics.
#include <doctest/doctest.h>

#include "retarget/nn/block_conv.h"
#include "retarget/nn/parallel.h"
#include "tests/nn/gradcheck.h"

namespace p2m::nn {
namespace {

using test::check_gradients;
using test::random_tensor;
using V = std::vector<Tensor>;

BlockConvPlanPtr small_plan(int stride) {
  // 4 input blocks of 2 channels, 3 output blocks of 3 channels, K = 3.
  return BlockConvPlan::make(BlockConvSpec{4, 2, 3, 3, 3, stride, {{0, 1}, {1, 2, 3}, {3}}});
}

// Straight from the definition, with every weight of the dense [C_out, C_in, K] and zeros where masked.
std::vector<float> dense_masked_weight(const BlockConvPlan& plan, const Tensor& w) {
  const auto& sp = plan.spec();
  int ci_all = plan.in_channels(), co_all = plan.out_channels(), k = sp.kernel;
  std::vector<float> dense(size_t(co_all) * ci_all * k, 0.0f);
  for (int o = 0; o < sp.n_out_blocks; ++o)
    for (int co = 0; co < sp.c_out; ++co)
      for (size_t l = 0; l < sp.reads[o].size(); ++l)
        for (int ci = 0; ci < sp.c_in; ++ci)
          for (int kk = 0; kk < k; ++kk) {
            int out_c = o * sp.c_out + co, in_c = sp.reads[o][l] * sp.c_in + ci;
            dense[(size_t(out_c) * ci_all + in_c) * k + kk] =
                w.data()[plan.weight_offset(o) + (int64_t(co) * sp.reads[o].size() + l) * sp.c_in * k + ci * k + kk];
          }
  return dense;
}

std::vector<double> naive_conv(const std::vector<float>& dense, const Tensor& x, int co_all, int k, int stride) {
  int b = x.dim(0), ci_all = x.dim(1), t_in = x.dim(2), t_out = (t_in - k) / stride + 1;
  std::vector<double> y(size_t(b) * co_all * t_out, 0.0);
  for (int bi = 0; bi < b; ++bi)
    for (int o = 0; o < co_all; ++o)
      for (int t = 0; t < t_out; ++t) {
        double s = 0;
        for (int i = 0; i < ci_all; ++i)
          for (int kk = 0; kk < k; ++kk)
            s += double(dense[(size_t(o) * ci_all + i) * k + kk]) * x.data()[(size_t(bi) * ci_all + i) * t_in + t * stride + kk];
        y[(size_t(bi) * co_all + o) * t_out + t] = s;
      }
  return y;
}

TEST_CASE("block conv equals a dense conv with a masked weight") {
  for (int stride : {1, 2}) {
    auto plan = small_plan(stride);
    Rng r(3);
    Tensor x = random_tensor({3, 8, 11}, r), w = random_tensor({static_cast<int>(plan->weight_count())}, r);
    Tensor y = block_conv1d(x, w, plan);
    std::vector<double> want = naive_conv(dense_masked_weight(*plan, w), x, plan->out_channels(), 3, stride);
    REQUIRE(y.shape() == Shape{3, 9, (11 - 3) / stride + 1});
    for (int64_t i = 0; i < y.numel(); ++i) REQUIRE(y.data()[i] == doctest::Approx(want[i]).epsilon(1e-5));
  }
}

TEST_CASE("block conv at the dog layer's size equals the dense masked oracle") {
  // 28 slots, 6 -> 12 channels, K = 15, stride 2, a band-shaped neighbourhood: large GEMMs and chunking.
  BlockConvSpec sp{28, 6, 28, 12, 15, 2, {}};
  for (int o = 0; o < 28; ++o) {
    std::vector<int> reads;
    for (int i = std::max(0, o - 3); i <= std::min(27, o + 3); ++i) reads.push_back(i);
    sp.reads.push_back(reads);
  }
  auto plan = BlockConvPlan::make(sp);
  Rng r(4);
  Tensor x = random_tensor({3, 168, 78}, r), w = random_tensor({static_cast<int>(plan->weight_count())}, r);
  Tensor y = block_conv1d(x, w, plan);
  std::vector<double> want = naive_conv(dense_masked_weight(*plan, w), x, 336, 15, 2);
  for (int64_t i = 0; i < y.numel(); ++i) REQUIRE(y.data()[i] == doctest::Approx(want[i]).epsilon(1e-4).scale(1.0));
}

TEST_CASE("block conv with outputs of at most one vector (tiles across batch elements) equals the oracle") {
  // K 15, stride 2, 46 inputs -> 16 outputs: one vector per row with AVX-512, so the tile's vectors are
  // batch elements: batches of 4 (4 per tile), 6 (2 per tile) and 5 (one per tile), a bias too.
  BlockConvSpec sp{6, 3, 6, 5, 15, 2, {}};
  for (int o = 0; o < 6; ++o) sp.reads.push_back(o == 0 ? std::vector<int>{0, 1, 2, 3, 4, 5} : std::vector<int>{o - 1, o});
  auto plan = BlockConvPlan::make(sp);
  for (int batch : {4, 6, 5}) {
    Rng r(40 + batch);
    Tensor x = random_tensor({batch, 18, 46}, r), w = random_tensor({static_cast<int>(plan->weight_count())}, r);
    Tensor bias = random_tensor({30}, r);
    Tensor y = block_conv1d(x, w, plan);
    Tensor yb = skeleton_conv(x, w, bias, plan, 0);
    std::vector<double> want = naive_conv(dense_masked_weight(*plan, w), x, 30, 15, 2);
    REQUIRE(y.shape() == Shape{batch, 30, 16});
    for (int64_t i = 0; i < y.numel(); ++i) {
      REQUIRE(y.data()[i] == doctest::Approx(want[i]).epsilon(1e-5).scale(1.0));
      REQUIRE(yb.data()[i] == doctest::Approx(want[i] + bias.data()[(i / 16) % 30]).epsilon(1e-5).scale(1.0));
    }
  }
}

TEST_CASE("conv1d matches a hand-computed PyTorch Conv1d with reflect padding") {
  // One channel, K = 3, pad 1: x = [1 2 3 4] -> reflect [2 1 2 3 4 3]; w = [1 0 -1], bias 0.5.
  Tensor x = Tensor::from({1, 1, 4}, {1, 2, 3, 4});
  Tensor w = Tensor::from({1, 1, 3}, {1, 0, -1});
  Tensor b = Tensor::from({1}, {0.5f});
  Tensor y = conv1d(x, w, b, 1, 1);
  std::vector<float> want{2 - 2 + 0.5f, 1 - 3 + 0.5f, 2 - 4 + 0.5f, 3 - 3 + 0.5f};
  REQUIRE(y.shape() == Shape{1, 1, 4});
  for (int i = 0; i < 4; ++i) CHECK(y.data()[i] == doctest::Approx(want[i]));
  Tensor y2 = conv1d(x, w, b, 2, 1);  // stride 2 keeps outputs 0 and 2
  REQUIRE(y2.shape() == Shape{1, 1, 2});
  CHECK(y2.data()[1] == doctest::Approx(want[2]));
}

TEST_CASE("grad: block conv, stride 1 and 2") {
  for (int stride : {1, 2}) {
    auto plan = small_plan(stride);
    Rng r(5);
    check_gradients("block_conv1d", [plan](const V& x) { return block_conv1d(x[0], x[1], plan); },
                    {random_tensor({2, 8, 8}, r), random_tensor({static_cast<int>(plan->weight_count())}, r)});
  }
}

TEST_CASE("grad: block conv input-gradient (transposed) form") {
  auto plan = small_plan(2);
  Rng r(6);
  int t_in = 8, t_out = plan->out_length(t_in);
  check_gradients("block_conv1d_input_grad", [plan, t_in](const V& x) { return block_conv1d_input_grad(x[0], x[1], plan, t_in); },
                  {random_tensor({2, 9, t_out}, r), random_tensor({static_cast<int>(plan->weight_count())}, r)});
}

TEST_CASE("grad: block conv weight-gradient form") {
  auto plan = small_plan(2);
  Rng r(7);
  int t_in = 9, t_out = plan->out_length(t_in);
  check_gradients("block_conv1d_weight_grad", [plan](const V& x) { return block_conv1d_weight_grad(x[0], x[1], plan); },
                  {random_tensor({2, 9, t_out}, r), random_tensor({2, 8, t_in}, r)});
}

TEST_CASE("grad: block conv weight-gradient form, stride 1 (taps in the vector lanes)") {
  auto plan = small_plan(1);
  Rng r(17);
  int t_in = 9, t_out = plan->out_length(t_in);
  check_gradients("block_conv1d_weight_grad s1", [plan](const V& x) { return block_conv1d_weight_grad(x[0], x[1], plan); },
                  {random_tensor({2, 9, t_out}, r), random_tensor({2, 8, t_in}, r)});
}

TEST_CASE("weight gradient at a layer's size (K 9-17, strides 1-3) equals the definition") {
  // 9 slots, 5 -> 7 channels: several channel tiles and row tiles, partial ones too. With 8 lanes K 9-16
  // take two tap vectors (stride 1 reads the input, 2 its phases, 3 an im2col copy), 17 the dot kernel;
  // with 16 lanes K <= 16 takes one.
  for (int kernel : {15, 9, 16, 17})
  for (int stride : {1, 2, 3}) {
    CAPTURE(kernel);
    CAPTURE(stride);
    BlockConvSpec sp{9, 5, 9, 7, kernel, stride, {}};
    for (int o = 0; o < 9; ++o) {
      std::vector<int> reads;
      for (int i = std::max(0, o - 2); i <= std::min(8, o + 1); ++i) reads.push_back(i);
      sp.reads.push_back(reads);
    }
    auto plan = BlockConvPlan::make(sp);
    Rng r(18);
    const int b = 3, t_in = 46, t_out = plan->out_length(t_in);
    Tensor x = random_tensor({b, 45, t_in}, r), g = random_tensor({b, 63, t_out}, r);
    Tensor dw = block_conv1d_weight_grad(g, x, plan);
    for (int o = 0; o < 9; ++o)
      for (int co = 0; co < sp.c_out; ++co)
        for (size_t l = 0; l < sp.reads[o].size(); ++l)
          for (int ci = 0; ci < sp.c_in; ++ci)
            for (int k = 0; k < kernel; ++k) {
              double want = 0;
              for (int bi = 0; bi < b; ++bi)
                for (int t = 0; t < t_out; ++t)
                  want += double(g.data()[(size_t(bi) * 63 + o * 7 + co) * t_out + t]) *
                          x.data()[(size_t(bi) * 45 + sp.reads[o][l] * 5 + ci) * t_in + t * stride + k];
              float got = dw.data()[plan->weight_offset(o) + (int64_t(co) * sp.reads[o].size() + l) * 5 * kernel + ci * kernel + k];
              REQUIRE(got == doctest::Approx(want).epsilon(1e-4).scale(1.0));
            }
  }
}

TEST_CASE("input gradient at a layer's size (K 15, stride 1 and 2, batch-wide tiles too) equals the definition") {
  // dx[b][i][t] = sum over (o, k, u) with t = s*u + k of W[o][i][k] g[b][o][u], from the dense masked weight.
  BlockConvSpec base{7, 4, 7, 5, 15, 1, {}};
  for (int o = 0; o < 7; ++o)
    base.reads.push_back(o == 3 ? std::vector<int>{0, 1, 2, 3, 4, 5, 6} : (o == 0 ? std::vector<int>{0} : std::vector<int>{o - 1, o}));
  for (int stride : {1, 2})
    for (int batch : {4, 5}) {
      BlockConvSpec sp = base;
      sp.stride = stride;
      auto plan = BlockConvPlan::make(sp);
      Rng r(50 + stride * 10 + batch);
      const int t_in = 46, t_out = plan->out_length(t_in);
      Tensor w = random_tensor({static_cast<int>(plan->weight_count())}, r), g = random_tensor({batch, 35, t_out}, r);
      Tensor dx = block_conv1d_input_grad(g, w, plan, t_in);
      const std::vector<float> dense = dense_masked_weight(*plan, w);
      for (int bi = 0; bi < batch; ++bi)
        for (int i = 0; i < 28; ++i)
          for (int t = 0; t < t_in; ++t) {
            double want = 0;
            for (int o = 0; o < 35; ++o)
              for (int k = 0; k < 15; ++k)
                if ((t - k) >= 0 && (t - k) % stride == 0 && (t - k) / stride < t_out)
                  want += double(dense[(size_t(o) * 28 + i) * 15 + k]) * g.data()[(size_t(bi) * 35 + o) * t_out + (t - k) / stride];
            REQUIRE(dx.data()[(size_t(bi) * 28 + i) * t_in + t] == doctest::Approx(want).epsilon(1e-4).scale(1.0));
          }
    }
}

TEST_CASE("grad: skeleton conv (pad + block conv + bias) through a nonlinearity") {
  auto plan = small_plan(2);
  Rng r(8);
  check_gradients("skeleton_conv", [plan](const V& x) { return square(skeleton_conv(x[0], x[1], x[2], plan, 1)); },
                  {random_tensor({2, 8, 7}, r), random_tensor({static_cast<int>(plan->weight_count())}, r), random_tensor({9}, r)});
}

TEST_CASE("block conv results do not depend on the thread count") {
  auto plan = small_plan(2);
  Rng r(9);
  Tensor x = random_tensor({4, 8, 20}, r), w = random_tensor({static_cast<int>(plan->weight_count())}, r);
  auto run = [&] {
    Tensor xl = x.clone(), wl = w.clone();
    xl.set_requires_grad(true);
    wl.set_requires_grad(true);
    Tensor y = block_conv1d(xl, wl, plan);
    auto g = grad({sum(square(y))}, {xl, wl});
    std::vector<float> all = y.to_vector();
    for (auto& t : g) for (float v : t.to_vector()) all.push_back(v);
    return all;
  };
  set_num_threads(1);
  auto one = run();
  set_num_threads(2);
  auto two = run();
  set_num_threads(1);
  CHECK(one == two);
}

}  // namespace
}  // namespace p2m::nn

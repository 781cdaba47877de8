// The bf16 products (precision.h, bf16_kernels.h): block conv forward and input gradient and the small
// GEMM of the critics' layers against a reference computed here in double, on shapes that leave
// remainders in every tile loop. Two references: the exact operands (error within bf16's 8-bit
// mantissa, growing like sqrt of the reduction length) and the operands rounded to bf16 (then only
// fp32 accumulation error remains). Skipped, with the reason, where the CPU has no AVX-512 BF16.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "retarget/nn/bf16_kernels.h"
#include "retarget/nn/block_conv.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/precision.h"
#include "tests/nn/gradcheck.h"

namespace p2m::nn {
namespace {

using test::random_tensor;

constexpr double kUnit = 1.0 / 256;       // bf16 keeps 8 significant bits: relative rounding <= 2^-8 / 2 each
constexpr double kFp32Unit = 1.0 / (1 << 24);

bool skip_without_bf16() {
  if (cpu_has_bf16()) return false;
  MESSAGE("skipped: this CPU has no AVX-512 BF16 (avx512_bf16), so the bf16 kernels cannot run here");
  return true;
}

double rounded(float v) {
  const uint32_t u = uint32_t(bf16::to_bf16(v)) << 16;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// One output element's references: the sum with exact operands, its error scale sqrt(sum (a b)^2), the
// sum of the bf16-rounded operands and its bound sum |a b|.
struct Ref {
  double exact = 0, sq = 0, bf = 0, abs_bf = 0;
  int terms = 0;
  void add(float a, float b) {
    exact += double(a) * b;
    sq += double(a) * b * (double(a) * b);
    const double p = rounded(a) * rounded(b);
    bf += p;
    abs_bf += std::fabs(p);
    ++terms;
  }
};

// Checks got against refs: within 6 standard deviations of the bf16 rounding error of the exact sum,
// within the fp32 summation bound of the rounded operands' sum, and (over all elements) visibly not
// fp32, so a silent fall-back to fp32 fails.
void check_products(const std::string& what, const float* got, const std::vector<Ref>& refs) {
  double worst_ratio = 0;
  for (size_t i = 0; i < refs.size(); ++i) {
    const Ref& r = refs[i];
    const double tol = 6 * kUnit * std::sqrt(r.sq) + 1e-6;
    INFO(what << " element " << i << ": got " << got[i] << ", exact " << r.exact << ", bf16 operands " << r.bf);
    REQUIRE(std::fabs(got[i] - r.exact) <= tol);
    REQUIRE(std::fabs(got[i] - r.bf) <= (r.terms + 2) * kFp32Unit * r.abs_bf + 1e-12);
    if (r.sq > 0) worst_ratio = std::max(worst_ratio, std::fabs(got[i] - r.exact) / std::sqrt(r.sq));
  }
  INFO(what << ": largest error / sqrt(sum (a b)^2) " << worst_ratio);
  CHECK(worst_ratio > 1e-4);  // fp32 products would stay near 1e-7
}

struct ConvCase {
  BlockConvSpec spec;
  int batch, t_in;
};

std::vector<ConvCase> conv_cases() {
  // Odd output channels (row remainders), K odd (a zero tap in the last pair) and even, t_out with a
  // partial last tile, a batch that tiles across elements (t_out <= 16, even batch) and one that
  // cannot, and several reads per block.
  std::vector<ConvCase> c;
  c.push_back({BlockConvSpec{5, 4, 4, 9, 15, 1, {{0, 1}, {1, 2, 3}, {3, 4}, {0, 4}}}, 3, 75});
  c.push_back({BlockConvSpec{5, 4, 4, 10, 15, 2, {{0, 1}, {1, 2, 3}, {3, 4}, {0, 4}}}, 2, 100});
  c.push_back({BlockConvSpec{3, 6, 3, 6, 4, 2, {{0}, {0, 1, 2}, {2}}}, 4, 30});
  c.push_back({BlockConvSpec{3, 2, 2, 12, 3, 1, {{0, 2}, {1}}}, 3, 20});
  c.push_back({BlockConvSpec{1, 6, 1, 14, 5, 2, {{0}}}, 5, 41});
  c.push_back({BlockConvSpec{4, 6, 3, 4, 15, 1, {{0, 1}, {1, 2}, {0, 2}}}, 2, 93});  // input block 3 read by none
  c.push_back({BlockConvSpec{2, 10, 2, 3, 4, 1, {{0, 1}, {1}}}, 4, 19});             // t_out 16: tiles across the batch
  c.push_back({BlockConvSpec{3, 4, 2, 5, 6, 2, {{0, 1}, {1, 2}}}, 3, 37});           // stride 2, K even, t_in odd
  return c;
}

// The input gradient's products are bf16 at any stride (the forward and the weight gradient only at 1
// and 2): the shapes above, a stride 3, and whole tiles of two batch elements (t_out 32, even batch) and of
// one (t_out 64), which add into d_x directly.
std::vector<ConvCase> input_grad_cases() {
  std::vector<ConvCase> c = conv_cases();
  c.push_back({BlockConvSpec{3, 4, 2, 7, 7, 3, {{0, 1}, {1, 2}}}, 2, 40});
  c.push_back({BlockConvSpec{3, 4, 2, 6, 5, 1, {{0, 1}, {1, 2}}}, 2, 36});
  c.push_back({BlockConvSpec{3, 6, 2, 6, 15, 2, {{0, 2}, {1, 2}}}, 3, 141});
  return c;
}

// The dense [C_out, C_in, K] weight value of (output channel, input channel, tap), zero where masked.
float weight_at(const BlockConvPlan& plan, const Tensor& w, int out_c, int in_c, int k) {
  const BlockConvSpec& sp = plan.spec();
  const int o = out_c / sp.c_out, co = out_c % sp.c_out, blk = in_c / sp.c_in, ci = in_c % sp.c_in;
  for (size_t l = 0; l < sp.reads[o].size(); ++l)
    if (sp.reads[o][l] == blk)
      return w.data()[plan.weight_offset(o) + ((int64_t(co) * sp.reads[o].size() + l) * sp.c_in + ci) * sp.kernel + k];
  return 0.0f;
}

TEST_CASE("bf16 rounding: nearest, ties to even, subnormals to signed zero") {
  auto bits = [](uint32_t u) {
    float f;
    std::memcpy(&f, &u, sizeof f);
    return bf16::to_bf16(f);
  };
  CHECK(bits(0x3f800000u) == 0x3f80);  // 1
  CHECK(bits(0x3f808000u) == 0x3f80);  // halfway, even below
  CHECK(bits(0x3f818000u) == 0x3f82);  // halfway, even above
  CHECK(bits(0x3f808001u) == 0x3f81);  // just above halfway
  CHECK(bits(0xbf80ffffu) == 0xbf81);
  CHECK(bits(0x00400000u) == 0x0000);  // subnormal
  CHECK(bits(0x80400000u) == 0x8000);
}

TEST_CASE("the product precision is fp32 unless set, and auto resolves by the CPU") {
  CHECK(matmul_precision() == MatmulPrecision::kFp32);  // gradient checks and all other tests run fp32
  MatmulPrecision p = MatmulPrecision::kAuto;
  std::string error;
  REQUIRE(resolve_precision(MatmulPrecision::kAuto, &p, &error));
  CHECK(p == (cpu_has_bf16() ? MatmulPrecision::kBf16 : MatmulPrecision::kFp32));
  CHECK(resolve_precision(MatmulPrecision::kFp32, &p, &error));
  CHECK(p == MatmulPrecision::kFp32);
  const bool ok = resolve_precision(MatmulPrecision::kBf16, &p, &error);
  CHECK(ok == cpu_has_bf16());
  if (!ok) CHECK(error.find("avx512_bf16") != std::string::npos);
  for (MatmulPrecision q : {MatmulPrecision::kAuto, MatmulPrecision::kFp32, MatmulPrecision::kBf16}) {
    MatmulPrecision back{};
    CHECK(parse_precision(precision_name(q), &back));
    CHECK(back == q);
  }
  CHECK_FALSE(parse_precision("fp16", &p));
}

TEST_CASE("bf16 block conv forward matches the double reference on odd shapes") {
  if (skip_without_bf16()) return;
  for (int threads : {1, 2}) {
    set_num_threads(threads);
    for (const ConvCase& cc : conv_cases()) {
      auto plan = BlockConvPlan::make(cc.spec);
      const BlockConvSpec& sp = plan->spec();
      Rng r(11);
      Tensor x = random_tensor({cc.batch, plan->in_channels(), cc.t_in}, r);
      Tensor w = random_tensor({static_cast<int>(plan->weight_count())}, r);
      Tensor y;
      {
        const PrecisionGuard bf(MatmulPrecision::kBf16);
        y = block_conv1d(x, w, plan);
      }
      const int t_out = plan->out_length(cc.t_in), co_all = plan->out_channels(), ci_all = plan->in_channels();
      REQUIRE(y.shape() == Shape{cc.batch, co_all, t_out});
      std::vector<Ref> refs(y.numel());
      for (int b = 0; b < cc.batch; ++b)
        for (int o = 0; o < co_all; ++o)
          for (int t = 0; t < t_out; ++t) {
            Ref& ref = refs[(size_t(b) * co_all + o) * t_out + t];
            for (int i = 0; i < ci_all; ++i)
              for (int k = 0; k < sp.kernel; ++k) {
                const float wv = weight_at(*plan, w, o, i, k);
                if (wv != 0.0f) ref.add(wv, x.data()[(size_t(b) * ci_all + i) * cc.t_in + t * sp.stride + k]);
              }
          }
      check_products(("block_conv1d K " + std::to_string(sp.kernel) + " stride " + std::to_string(sp.stride)), y.data(),
                     refs);
    }
  }
  set_num_threads(1);
}

TEST_CASE("bf16 block conv input gradient matches the double reference on odd shapes") {
  if (skip_without_bf16()) return;
  for (int threads : {1, 2})
  for (const ConvCase& cc : input_grad_cases()) {
    set_num_threads(threads);
    auto plan = BlockConvPlan::make(cc.spec);
    const BlockConvSpec& sp = plan->spec();
    const int t_out = plan->out_length(cc.t_in), co_all = plan->out_channels(), ci_all = plan->in_channels();
    Rng r(12);
    Tensor g = random_tensor({cc.batch, co_all, t_out}, r);
    Tensor w = random_tensor({static_cast<int>(plan->weight_count())}, r);
    Tensor dx;
    {
      const PrecisionGuard bf(MatmulPrecision::kBf16);
      dx = block_conv1d_input_grad(g, w, plan, cc.t_in);
    }
    REQUIRE(dx.shape() == Shape{cc.batch, ci_all, cc.t_in});
    std::vector<Ref> refs(dx.numel());
    for (int b = 0; b < cc.batch; ++b)
      for (int o = 0; o < co_all; ++o)
        for (int t = 0; t < t_out; ++t)
          for (int i = 0; i < ci_all; ++i)
            for (int k = 0; k < sp.kernel; ++k) {
              const float wv = weight_at(*plan, w, o, i, k);
              if (wv != 0.0f)
                refs[(size_t(b) * ci_all + i) * cc.t_in + t * sp.stride + k].add(wv, g.data()[(size_t(b) * co_all + o) * t_out + t]);
            }
    check_products(("block_conv1d_input_grad K " + std::to_string(sp.kernel) + " stride " + std::to_string(sp.stride)),
                   dx.data(), refs);
  }
  set_num_threads(1);
}

TEST_CASE("bf16 block conv weight gradient matches the double reference on odd shapes") {
  if (skip_without_bf16()) return;
  for (const ConvCase& cc : conv_cases()) {
    auto plan = BlockConvPlan::make(cc.spec);
    const BlockConvSpec& sp = plan->spec();
    const int t_out = plan->out_length(cc.t_in), co_all = plan->out_channels(), ci_all = plan->in_channels();
    Rng r(15);
    Tensor g = random_tensor({cc.batch, co_all, t_out}, r);
    Tensor x = random_tensor({cc.batch, ci_all, cc.t_in}, r);
    Tensor dw;
    {
      const PrecisionGuard bf(MatmulPrecision::kBf16);
      dw = block_conv1d_weight_grad(g, x, plan);
    }
    REQUIRE(dw.numel() == plan->weight_count());
    std::vector<Ref> refs(dw.numel());
    for (int o = 0; o < sp.n_out_blocks; ++o)
      for (int co = 0; co < sp.c_out; ++co)
        for (size_t l = 0; l < sp.reads[o].size(); ++l)
          for (int ci = 0; ci < sp.c_in; ++ci)
            for (int k = 0; k < sp.kernel; ++k) {
              Ref& ref = refs[plan->weight_offset(o) + ((int64_t(co) * sp.reads[o].size() + l) * sp.c_in + ci) * sp.kernel + k];
              const int out_c = o * sp.c_out + co, in_c = sp.reads[o][l] * sp.c_in + ci;
              for (int b = 0; b < cc.batch; ++b)
                for (int t = 0; t < t_out; ++t)
                  ref.add(g.data()[(size_t(b) * co_all + out_c) * t_out + t], x.data()[(size_t(b) * ci_all + in_c) * cc.t_in + t * sp.stride + k]);
            }
    check_products(("block_conv1d_weight_grad K " + std::to_string(sp.kernel) + " stride " + std::to_string(sp.stride)),
                   dw.data(), refs);
  }
}

TEST_CASE("bf16 small products (the critics' layers) match the double reference") {
  if (skip_without_bf16()) return;
  // n with a row remainder, k odd (a zero pair) and deeper than one 256-deep panel, m of 2 and 4 vectors.
  struct Dims {
    int n, k, m;
  };
  for (Dims d : {Dims{13, 7, 32}, Dims{37, 301, 64}, Dims{5, 6, 96}, Dims{1030, 64, 64}}) {
    Rng r(13);
    Tensor a = random_tensor({d.n, d.k}, r), b = random_tensor({d.k, d.m}, r);
    Tensor y;
    {
      const PrecisionGuard bf(MatmulPrecision::kBf16);
      y = matmul_2d(a, b, false, false);
    }
    std::vector<Ref> refs(size_t(d.n) * d.m);
    for (int i = 0; i < d.n; ++i)
      for (int j = 0; j < d.m; ++j)
        for (int p = 0; p < d.k; ++p) refs[size_t(i) * d.m + j].add(a.data()[size_t(i) * d.k + p], b.data()[size_t(p) * d.m + j]);
    check_products(("matmul_2d " + std::to_string(d.n) + "x" + std::to_string(d.k) + "x" + std::to_string(d.m)), y.data(),
                   refs);
  }
}

TEST_CASE("bf16 products with the right side given transposed (a Linear's weight) match the double reference") {
  if (skip_without_bf16()) return;
  // k odd (the last pair half zero) and deeper than a 256-deep panel; m of 2, 4 and 6 vectors, so that
  // the 16-row blocks of the weight's pairing end inside and at the end of w.
  struct Dims {
    int n, k, m;
  };
  for (Dims d : {Dims{13, 7, 32}, Dims{37, 301, 64}, Dims{5, 6, 96}, Dims{70, 1728, 128}}) {
    Rng r(19);
    Tensor a = random_tensor({d.n, d.k}, r), w = random_tensor({d.m, d.k}, r);
    Tensor w_t = Tensor::empty(Shape{d.k, d.m});
    for (int j = 0; j < d.m; ++j)
      for (int p = 0; p < d.k; ++p) w_t.data()[size_t(p) * d.m + j] = w.data()[size_t(j) * d.k + p];
    Tensor y, y_plain;
    {
      const PrecisionGuard bf(MatmulPrecision::kBf16);
      y = matmul_2d(a, w, false, true);
      y_plain = matmul_2d(a, w_t, false, false);
    }
    const std::string what = "matmul_2d x w^T " + std::to_string(d.n) + "x" + std::to_string(d.k) + "x" + std::to_string(d.m);
    std::vector<Ref> refs(size_t(d.n) * d.m);
    for (int i = 0; i < d.n; ++i)
      for (int j = 0; j < d.m; ++j)
        for (int p = 0; p < d.k; ++p) refs[size_t(i) * d.m + j].add(a.data()[size_t(i) * d.k + p], w.data()[size_t(j) * d.k + p]);
    check_products(what, y.data(), refs);
    // The same rounded pairs in the same order as pairing the transposed copy: equal bits.
    for (size_t i = 0; i < refs.size(); ++i) {
      INFO(what << " element " << i);
      REQUIRE(y.data()[i] == y_plain.data()[i]);
    }
  }
}

TEST_CASE("bf16 linear_leaky_relu: bias and activation on the tiles equal a separate pass over the bf16 product") {
  if (skip_without_bf16()) return;
  Rng r(17);
  Tensor x = random_tensor({45, 70}, r), w = random_tensor({64, 70}, r), b = random_tensor({64}, r);
  Tensor fused, product;
  {
    const PrecisionGuard bf(MatmulPrecision::kBf16);
    fused = linear_leaky_relu(x, w, b, 0.2f);
    product = matmul_2d(x, w, false, true);  // the same bf16 product, without the epilogue
  }
  for (int i = 0; i < 45; ++i)
    for (int j = 0; j < 64; ++j) {
      const float v = product.data()[i * 64 + j] + b.data()[j];
      const float want = v > 0 ? v : 0.2f * v;
      INFO("row " << i << " column " << j);
      REQUIRE(fused.data()[i * 64 + j] == doctest::Approx(want).epsilon(1e-6).scale(1e-6));
    }
}

TEST_CASE("bf16 tall products (the critics' weight gradients, a^T b over many rows) match the double reference") {
  if (skip_without_bf16()) return;
  // An odd row count over two row chunks, n with a remainder of the 6-row tile, m of 3 and 4 vectors.
  struct Dims {
    int rows, n, m;
  };
  for (Dims d : {Dims{4101, 13, 48}, Dims{1500, 6, 64}, Dims{1025, 128, 80}}) {
    Rng r(16);
    Tensor a = random_tensor({d.rows, d.n}, r), b = random_tensor({d.rows, d.m}, r);
    Tensor y;
    {
      const PrecisionGuard bf(MatmulPrecision::kBf16);
      y = matmul_2d(a, b, true, false);
    }
    REQUIRE(y.shape() == Shape{d.n, d.m});
    std::vector<Ref> refs(size_t(d.n) * d.m);
    for (int p = 0; p < d.rows; ++p)
      for (int i = 0; i < d.n; ++i)
        for (int j = 0; j < d.m; ++j) refs[size_t(i) * d.m + j].add(a.data()[size_t(p) * d.n + i], b.data()[size_t(p) * d.m + j]);
    check_products(("matmul_2d transposed " + std::to_string(d.rows) + "x" + std::to_string(d.n) + "x" + std::to_string(d.m)),
                   y.data(), refs);
  }
}

TEST_CASE("bf16 double backward (a gradient penalty through conv and linear) stays close to fp32") {
  if (skip_without_bf16()) return;
  auto plan = BlockConvPlan::make(BlockConvSpec{4, 6, 4, 12, 15, 2, {{0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3}}});
  Rng r(14);
  Tensor x0 = random_tensor({4, plan->in_channels(), 40}, r);
  Tensor w = random_tensor({static_cast<int>(plan->weight_count())}, r, -0.1f, 0.1f);
  Tensor bias = random_tensor({plan->out_channels()}, r);
  Tensor lw = random_tensor({64, plan->out_channels()}, r, -0.2f, 0.2f), lb = random_tensor({64}, r);
  w.set_requires_grad(true);
  lw.set_requires_grad(true);
  auto penalty_grads = [&] {
    Tensor x = x0.detach();
    x.set_requires_grad(true);
    Tensor h = skeleton_conv(x, w, bias, plan, 7);                                   // [B, C, T]
    Tensor rows = reshape(permute(h, {0, 2, 1}), Shape{-1, plan->out_channels()});  // [B T, C]
    Tensor score = sum(linear_leaky_relu(rows, lw, lb, 0.2f));
    Tensor d_x = grad({score}, {x}, true)[0];
    Tensor gp = sum(square(d_x));
    return grad({gp}, {w, lw}, false);
  };
  const std::vector<Tensor> want = penalty_grads();
  std::vector<Tensor> got;
  {
    const PrecisionGuard bf(MatmulPrecision::kBf16);
    got = penalty_grads();
  }
  for (size_t i = 0; i < want.size(); ++i) {
    double diff = 0, norm = 0;
    for (int64_t e = 0; e < want[i].numel(); ++e) {
      REQUIRE(std::isfinite(got[i].data()[e]));
      diff += std::pow(double(got[i].data()[e]) - want[i].data()[e], 2);
      norm += std::pow(double(want[i].data()[e]), 2);
    }
    INFO("gradient " << i << ": relative difference " << std::sqrt(diff / norm));
    CHECK(std::sqrt(diff / norm) < 3e-2);
    CHECK(std::sqrt(diff / norm) > 0);  // the bf16 path did run
  }
}

}  // namespace
}  // namespace p2m::nn

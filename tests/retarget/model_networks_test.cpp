// Skeleton layers and networks: docs/method.md's worked dog shapes, masking, init bounds, the residual.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "retarget/networks.h"
#include "retarget/nn/ops.h"
#include "tests/reference_skeletons.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

using p2m::test::kDogParents;
using p2m::test::kTrexParents;

TopologyPlan plan(const std::vector<int>& parents) {
  auto r = plan_topology(parents);
  REQUIRE_MESSAGE(r, r.message());
  return *r;
}

nn::Tensor randn(const nn::Shape& s, nn::Rng& rng) {
  nn::Tensor t = nn::Tensor::empty(s);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = rng.normal();
  return t;
}

}  // namespace

TEST_CASE("the dog encoder follows docs/method.md's worked shapes layer by layer") {
  const TopologyPlan p = plan(kDogParents);
  nn::ParamStore store;
  nn::Rng rng(1);
  SkeletonConv c0(store, "c0", p.layers[0].neighbours, 6, 12, 15, 2, rng);
  SkeletonPool p0(p.layers[0].in_slots, 12, p.layers[0].pool_groups);
  SkeletonConv c1(store, "c1", p.layers[1].neighbours, 12, 24, 15, 2, rng);
  SkeletonPool p1(p.layers[1].in_slots, 24, p.layers[1].pool_groups);
  nn::Tensor x = randn(nn::Shape{2, 168, 64}, rng);
  nn::Tensor h = c0.forward(x);
  CHECK(h.shape() == nn::Shape{2, 336, 32});
  h = p0.forward(h);
  CHECK(h.shape() == nn::Shape{2, 204, 32});
  h = c1.forward(h);
  CHECK(h.shape() == nn::Shape{2, 408, 16});
  h = p1.forward(h);
  CHECK(h.shape() == nn::Shape{2, 216, 16});
}

TEST_CASE("encoder, decoder, generator and both discriminators produce the expected shapes") {
  const TopologyPlan ps = plan(kDogParents), pt = plan(kTrexParents);
  nn::ParamStore store;
  nn::Rng rng(2);
  ModelConfig cfg;
  auto enc = std::make_shared<Encoder>(store, "enc", ps, cfg, rng);
  auto dec = std::make_shared<Decoder>(store, "dec", pt, cfg, rng);
  nn::Tensor x = randn(nn::Shape{2, 168, 64}, rng);
  CHECK(enc->forward(x).shape() == nn::Shape{2, 216, 16});
  CHECK(enc->latent_channels() == 24);
  Generator g(enc, dec, cfg.residual_scale);
  nn::Tensor y = g.forward(x);
  CHECK(y.shape() == nn::Shape{2, 174, 64});
  PoseDiscriminator dp(store, "dp", 29, cfg, rng);
  CHECK(dp.forward(y).shape() == nn::Shape{2, 64, 27});
  MotionDiscriminator dm(store, "dm", ps, cfg, rng);
  CHECK(dm.forward(x).shape() == nn::Shape{2, 9, 16});
}

TEST_CASE("a skeleton conv output slot ignores input slots outside its neighbourhood") {
  const TopologyPlan p = plan(kDogParents);
  nn::ParamStore store;
  nn::Rng rng(3);
  SkeletonConv conv(store, "c", p.layers[0].neighbours, 6, 12, 15, 2, rng);
  const int out_slot = 5;
  const auto& nb = p.layers[0].neighbours[out_slot];
  int outside = -1;
  for (int s = 0; s < p.layers[0].in_slots && outside < 0; ++s)
    if (std::find(nb.begin(), nb.end(), s) == nb.end()) outside = s;
  REQUIRE(outside >= 0);
  nn::Tensor x = randn(nn::Shape{1, 168, 32}, rng);
  nn::Tensor x2 = x.clone();
  for (int c = 0; c < 6; ++c)
    for (int t = 0; t < 32; ++t) x2.data()[(outside * 6 + c) * 32 + t] += 3.0f;
  nn::Tensor y = conv.forward(x), y2 = conv.forward(x2);
  for (int c = 0; c < 12; ++c)
    for (int t = 0; t < 16; ++t) CHECK(y.data()[(out_slot * 12 + c) * 16 + t] == y2.data()[(out_slot * 12 + c) * 16 + t]);
  // ...while a neighbour does change it.
  nn::Tensor x3 = x.clone();
  x3.data()[(nb.front() * 6) * 32 + 10] += 3.0f;
  nn::Tensor y3 = conv.forward(x3);
  double diff = 0;
  for (int c = 0; c < 12; ++c)
    for (int t = 0; t < 16; ++t) diff += std::fabs(y3.data()[(out_slot * 12 + c) * 16 + t] - y.data()[(out_slot * 12 + c) * 16 + t]);
  CHECK(diff > 1e-3);
}

TEST_CASE("each conv block is initialised within 1/sqrt of its own fan-in and uses most of the range") {
  const TopologyPlan p = plan(kDogParents);
  nn::ParamStore store;
  nn::Rng rng(4);
  SkeletonConv conv(store, "c", p.layers[0].neighbours, 6, 12, 15, 2, rng);
  const auto& plan_ = *conv.plan();
  for (int o = 0; o < conv.slots(); ++o) {
    const float bound = 1.0f / std::sqrt(float(plan_.fan_in(o)));
    const float* w = conv.weight().data() + plan_.weight_offset(o);
    float lo = 1e9f, hi = -1e9f;
    for (int64_t k = 0; k < int64_t(12) * plan_.fan_in(o); ++k) {
      lo = std::min(lo, w[k]);
      hi = std::max(hi, w[k]);
    }
    CHECK(lo >= -bound);
    CHECK(hi <= bound);
    CHECK(hi - lo > 1.8f * bound);  // thousands of draws span nearly the whole interval
    for (int c = 0; c < 12; ++c) CHECK(std::fabs(conv.bias().data()[o * 12 + c]) <= bound);
  }
}

TEST_CASE("with a zero decoder output the generator's root and velocity slots equal the input's") {
  const TopologyPlan ps = plan(kDogParents), pt = plan(kTrexParents);
  nn::ParamStore enc_store, dec_store;
  nn::Rng rng(5);
  ModelConfig cfg;
  auto enc = std::make_shared<Encoder>(enc_store, "enc", ps, cfg, rng);
  auto dec = std::make_shared<Decoder>(dec_store, "dec", pt, cfg, rng);
  std::fill_n(dec_store.values(), dec_store.size(), 0.0f);  // every decoder weight and bias: net == 0
  Generator g(enc, dec, cfg.residual_scale);
  nn::Tensor x = randn(nn::Shape{2, 168, 16}, rng);
  nn::Tensor y = g.forward(x);
  REQUIRE(y.shape() == nn::Shape{2, 174, 16});
  for (int b = 0; b < 2; ++b)
    for (int c = 0; c < 6; ++c)
      for (int t = 0; t < 16; ++t) {
        CHECK(y.data()[(b * 174 + c) * 16 + t] == x.data()[(b * 168 + c) * 16 + t]);
        CHECK(y.data()[(b * 174 + 168 + c) * 16 + t] == x.data()[(b * 168 + 162 + c) * 16 + t]);
      }
  for (int c = 6; c < 168; ++c) CHECK(y.data()[c * 16 + 3] == 0.0f);
}

TEST_CASE("the residual adds 0.1 of the network output to the input's root slot") {
  const TopologyPlan ps = plan(kDogParents);
  nn::ParamStore store;
  nn::Rng rng(6);
  ModelConfig cfg;
  auto enc = std::make_shared<Encoder>(store, "enc", ps, cfg, rng);
  auto dec = std::make_shared<Decoder>(store, "dec", ps, cfg, rng);
  Generator g(enc, dec, 0.1f);
  nn::Tensor net = nn::Tensor::full(nn::Shape{1, 168, 4}, 2.0f), x = nn::Tensor::full(nn::Shape{1, 168, 4}, 1.0f);
  nn::Tensor y = g.apply_residual(net, x);
  CHECK(y.data()[0] == doctest::Approx(1.2f));          // root: 0.1 * 2 + 1
  CHECK(y.data()[6 * 4] == doctest::Approx(2.0f));      // other slots: the net alone
  CHECK(y.data()[162 * 4] == doctest::Approx(1.2f));    // velocity slot
}

namespace {
// Gradients that are the same sums added up in another order: equal to float rounding of the largest.
void check_same_sums(const std::vector<float>& got, const std::vector<float>& want) {
  REQUIRE(got.size() == want.size());
  double worst = 0, scale = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    worst = std::max(worst, std::fabs(double(got[i]) - want[i]));
    scale = std::max(scale, std::fabs(double(want[i])));
  }
  CHECK(scale > 0);
  CHECK(worst <= 1e-5 * scale);
}

// The dog's and the T.rex's plans, a parameter store, and the gradient of one parameter for a loss.
struct GeneratorParts {
  const TopologyPlan ps = plan(kDogParents), pt = plan(kTrexParents);
  nn::ParamStore store;
  ModelConfig cfg;
  std::vector<float> grad_of(const nn::Tensor& param, const nn::Tensor& loss) {
    store.zero_grad();
    loss.backward();
    return param.grad().to_vector();
  }
};
}  // namespace

TEST_CASE("decoding a shared encoding gives what each generator's forward gives, values and weight gradients") {
  // G = Enc_S + Dec_T and AE = Enc_S + Dec_S: the iteration encodes x once for both.
  GeneratorParts n;
  nn::Rng rng(7);
  auto enc = std::make_shared<Encoder>(n.store, "enc", n.ps, n.cfg, rng);
  auto dec_t = std::make_shared<Decoder>(n.store, "dec_t", n.pt, n.cfg, rng);
  auto dec_s = std::make_shared<Decoder>(n.store, "dec_s", n.ps, n.cfg, rng);
  Generator g(enc, dec_t, n.cfg.residual_scale), ae(enc, dec_s, n.cfg.residual_scale);
  nn::Tensor x = randn(nn::Shape{2, 168, 16}, rng);
  const nn::Tensor enc_weight = n.store.params()[0];  // enc.conv0.weight: reached through both paths
  nn::Tensor z = enc->forward(x);
  nn::Tensor y_shared = g.decode(z, x), a_shared = ae.decode(z, x);
  nn::Tensor y_own = g.forward(x), a_own = ae.forward(x);
  CHECK(y_shared.to_vector() == y_own.to_vector());
  CHECK(a_shared.to_vector() == a_own.to_vector());
  const std::vector<float> shared = n.grad_of(enc_weight, nn::add(nn::sum(nn::square(y_shared)), nn::sum(nn::square(a_shared))));
  const std::vector<float> own = n.grad_of(enc_weight, nn::add(nn::sum(nn::square(y_own)), nn::sum(nn::square(a_own))));
  check_same_sums(shared, own);
}

TEST_CASE("decoding two latents together gives what each generator's own decode gives, values and weight gradients") {
  // F = Enc_T + Dec_S and AE = Enc_S + Dec_S: the iteration runs Dec_S once over both batches.
  GeneratorParts n;
  nn::Rng rng(9);
  auto enc_s = std::make_shared<Encoder>(n.store, "enc_s", n.ps, n.cfg, rng);
  auto enc_t = std::make_shared<Encoder>(n.store, "enc_t", n.pt, n.cfg, rng);
  auto dec_s = std::make_shared<Decoder>(n.store, "dec_s", n.ps, n.cfg, rng);
  Generator f(enc_t, dec_s, n.cfg.residual_scale), ae(enc_s, dec_s, n.cfg.residual_scale);
  nn::Tensor x = randn(nn::Shape{2, 168, 16}, rng), y = randn(nn::Shape{2, 174, 16}, rng);
  const nn::Tensor zt = enc_t->forward(y), zs = enc_s->forward(x);
  // A decoder weight reached only through Dec_S, once per half.
  const nn::Tensor dec_weight = n.store.params()[n.store.params().size() - 2];
  auto [cycle, autoenc] = decode_together(f, zt, y, ae, zs, x);
  nn::Tensor cycle_own = f.decode(zt, y), autoenc_own = ae.decode(zs, x);
  CHECK(cycle.shape() == cycle_own.shape());
  CHECK(cycle.to_vector() == cycle_own.to_vector());  // per sample the same products in the same order
  CHECK(autoenc.to_vector() == autoenc_own.to_vector());
  const std::vector<float> together = n.grad_of(dec_weight, nn::add(nn::sum(nn::square(cycle)), nn::mul_scalar(nn::sum(nn::abs(autoenc)), 3.0f)));
  const std::vector<float> own = n.grad_of(dec_weight, nn::add(nn::sum(nn::square(cycle_own)), nn::mul_scalar(nn::sum(nn::abs(autoenc_own)), 3.0f)));
  check_same_sums(together, own);
}

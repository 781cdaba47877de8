// Loss terms by hand, and the WGAN-GP's parameter gradient (through double backward) against
// central finite differences on a tiny pose discriminator.
#include <doctest/doctest.h>

#include <cmath>

#include "retarget/losses.h"
#include "retarget/networks.h"
#include "retarget/nn/ops.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

DomainInfo unit_domain(int ees, float h) {
  DomainInfo d;
  d.chain_lengths.assign(ees, h);
  d.reference_positions.assign(3 * ees, 0.0f);
  return d;
}

nn::Tensor randn(const nn::Shape& s, nn::Rng& rng) {
  nn::Tensor t = nn::Tensor::empty(s);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = rng.normal();
  return t;
}

}  // namespace

TEST_CASE("the end-effector offset loss compares positions in units of chain length") {
  // One end-effector, one frame: target at (2, 0, 0) with h = 2, source at (0, 3, 0) with h = 1.
  DomainInfo t = unit_domain(1, 2.0f), s = unit_domain(1, 1.0f);
  nn::Tensor et = nn::Tensor::from(nn::Shape{1, 1, 1, 3}, {2, 0, 0});
  nn::Tensor es = nn::Tensor::from(nn::Shape{1, 1, 1, 3}, {0, 3, 0});
  CHECK(ee_offset_loss(et, t, es, s).item() == doctest::Approx(1.0 + 9.0));
  // Rest positions are subtracted first.
  t.reference_positions = {2, 0, 0};
  s.reference_positions = {0, 3, 0};
  CHECK(ee_offset_loss(et, t, es, s).item() == doctest::Approx(0.0));
}

TEST_CASE("the end-effector velocity loss averages over consecutive frame pairs") {
  DomainInfo t = unit_domain(1, 1.0f), s = unit_domain(1, 1.0f);
  // Target moves 1 then 0 along x; the source stands still: (1 + 0) / 2.
  nn::Tensor et = nn::Tensor::from(nn::Shape{1, 3, 1, 3}, {0, 0, 0, 1, 0, 0, 1, 0, 0});
  nn::Tensor es = nn::Tensor::zeros(nn::Shape{1, 3, 1, 3});
  CHECK(ee_velocity_loss(et, t, es, s).item() == doctest::Approx(0.5));
}

TEST_CASE("the contact loss is the foot speed over h where the source foot is in contact") {
  DomainInfo t = unit_domain(2, 2.0f);
  // Two end-effectors, the first a foot; it moves 4 between frames 0 and 1, then 0.
  nn::Tensor et = nn::Tensor::from(nn::Shape{1, 3, 2, 3}, {0, 0, 0, 9, 9, 9, 4, 0, 0, 9, 9, 9, 4, 0, 0, 0, 0, 0});
  nn::Tensor c = nn::Tensor::from(nn::Shape{1, 3, 1}, {1, 1, 1});  // c_0 has no previous frame: ignored
  CHECK(contact_loss(et, t, c, {0}).item() == doctest::Approx((4.0 / 2.0 + 0.0) / 2.0).epsilon(1e-4));
  nn::Tensor none = nn::Tensor::zeros(nn::Shape{1, 3, 1});
  CHECK(contact_loss(et, t, none, {0}).item() == 0.0f);
}

TEST_CASE("the planted-foot loss is |height| / h on the source's contact frames, the penetration loss the depth") {
  DomainInfo t = unit_domain(2, 2.0f);
  t.skeleton.up_axis = 2;
  // Two end-effectors, the second a foot, Z up; its heights over 3 frames: 0.4, -1, 0.
  nn::Tensor et = nn::Tensor::from(nn::Shape{1, 3, 2, 3}, {9, 9, 9, 0, 0, 0.4f, 9, 9, 9, 0, 0, -1, 9, 9, 9, 0, 0, 0});
  nn::Tensor c = nn::Tensor::from(nn::Shape{1, 3, 1}, {1, 1, 0});
  // Contact on frames 0 and 1: (0.4 / 2 + 1 / 2) / 2.
  CHECK(ground_contact_loss(et, t, c, {1}).item() == doctest::Approx(0.35));
  CHECK(ground_contact_loss(et, t, nn::Tensor::zeros(nn::Shape{1, 3, 1}), {1}).item() == 0.0f);
  // Only frame 1 is below: (1 / 2) / 3 frames.
  CHECK(penetration_loss(et, t, {1}).item() == doctest::Approx(0.5 / 3.0));
  // With a sole of 0.6 the foot is measured from 0.6: heights -0.2, -1.6, -0.6. Planted: (0.2 / 2 + 1.6 / 2) / 2;
  // below on every frame: (0.2 / 2 + 1.6 / 2 + 0.6 / 2) / 3.
  t.soles = {0.0f, 0.6f};
  CHECK(ground_contact_loss(et, t, c, {1}).item() == doctest::Approx(0.45));
  CHECK(penetration_loss(et, t, {1}).item() == doctest::Approx(1.2 / 3.0));
  t.soles = {0.0f, -1.0f};  // a sole at -1: frame 1 stands on it, nothing is below
  CHECK(penetration_loss(et, t, {1}).item() == doctest::Approx(0.0));
}

TEST_CASE("the critic loss is half of mean fake minus mean real") {
  nn::Tensor real = nn::Tensor::from(nn::Shape{2}, {1, 3}), fake = nn::Tensor::from(nn::Shape{2}, {-1, 0});
  CHECK(critic_loss(real, fake, 0.5f).item() == doctest::Approx(0.5 * (-0.5 - 2.0)));
}

TEST_CASE("the gradient penalty of a linear critic with unit-norm gradient is zero") {
  // D(x) = sum over a frame of w . x with |w| = 1 has gradient norm exactly 1 per frame.
  nn::Rng rng(7);
  nn::Tensor w = nn::Tensor::zeros(nn::Shape{1, 12, 1});
  w.data()[3] = 0.6f;
  w.data()[7] = 0.8f;
  auto critic = [&](const nn::Tensor& x) { return nn::sum(nn::mul(x, w), 1); };
  nn::Tensor real = randn(nn::Shape{2, 12, 5}, rng), fake = randn(nn::Shape{2, 12, 5}, rng);
  CHECK(gradient_penalty(critic, real, fake, GradientPenaltyForm::kPerSample, PenaltyUnit::kFrame, rng).item() ==
        doctest::Approx(0.0).scale(1.0));
  // Per window the same critic has norm sqrt(T): penalty (sqrt(5) - 1)^2.
  CHECK(gradient_penalty(critic, real, fake, GradientPenaltyForm::kPerSample, PenaltyUnit::kWindow, rng).item() ==
        doctest::Approx((std::sqrt(5.0) - 1) * (std::sqrt(5.0) - 1)).epsilon(1e-4));
}

TEST_CASE("the gradient penalty's parameter gradient matches central finite differences") {
  ModelConfig cfg;
  cfg.pose_joint_features = 4;
  cfg.pose_whole_hidden = 5;
  nn::ParamStore store;
  nn::Rng init(8);
  PoseDiscriminator d(store, "d", 4, cfg, init);  // 2 scored joints
  nn::Rng data(9);
  nn::Tensor real = randn(nn::Shape{2, 24, 3}, data), fake = randn(nn::Shape{2, 24, 3}, data);
  auto critic = [&](const nn::Tensor& x) { return d.forward(x); };
  for (GradientPenaltyForm form : {GradientPenaltyForm::kPerSample, GradientPenaltyForm::kReleased}) {
    const nn::Rng alpha_rng(10);  // the same interpolation points for every evaluation
    auto penalty = [&] {
      nn::Rng r = alpha_rng;
      return gradient_penalty(critic, real, fake, form, PenaltyUnit::kFrame, r);
    };
    store.zero_grad();
    penalty().backward();
    std::vector<float> analytic(store.grads(), store.grads() + store.size());
    // Leaky ReLU makes the critic's input gradient jump where a pre-activation crosses 0; a
    // difference that changes with the step straddles such a jump and says nothing about the gradient.
    auto central = [&](float* p, float h) {
      const float keep = *p;
      *p = keep + h;
      const double up = penalty().item();
      *p = keep - h;
      const double down = penalty().item();
      *p = keep;
      return (up - down) / (2.0 * h);
    };
    int checked = 0;
    for (int64_t i = 0; i < store.size(); i += 5) {
      const double numeric = central(store.values() + i, 2e-3f), half = central(store.values() + i, 1e-3f);
      if (std::fabs(numeric - half) > 1e-2 * std::max(1.0, std::fabs(numeric))) continue;
      CHECK_MESSAGE(std::fabs(numeric - analytic[i]) <= 2e-2 * std::max(1.0, std::fabs(numeric)),
                    "param " << i << ": numeric " << numeric << " analytic " << analytic[i]);
      ++checked;
    }
    CHECK(checked > 20);
    double total = 0;
    for (float g : analytic) total += std::fabs(g);
    CHECK(total > 1e-3);  // the penalty does reach the critic's parameters
  }
}

TEST_CASE("the root term: per-frame root and displacement errors, plus the window's mean displacement error times T") {
  // B = 1, T = 4, two slots (a root slot and the velocity slot), grounded: channel 1 is the height.
  const int t = 4, c = 12;
  nn::Tensor x = nn::Tensor::zeros(nn::Shape{1, c, t});
  nn::Tensor y = nn::Tensor::zeros(nn::Shape{1, c, t});
  y.data()[0 * t + 2] = 1.0f;                       // root slot channel 0, one frame off by 1
  for (int f = 0; f < t; ++f) y.data()[6 * t + f] = 0.5f;  // vx: a constant bias of 0.5
  y.data()[7 * t + 1] = 3.0f;                       // the height channel: not counted
  y.data()[8 * t + 0] = 2.0f;                       // vz: +2 then -2, zero mean
  y.data()[8 * t + 3] = -2.0f;
  // Per frame: (1 + 4 * 0.25 + 4 + 4) / (8 channels * 4 frames) = 10 / 32. Travel: vx's mean error is 0.5,
  // vz's 0, so (0.25 + 0) * T / (2 channels) = 0.5.
  CHECK(root_loss(y, x, 1).item() == doctest::Approx(10.0 / 32.0 + 0.5));
  // The integrated root (no height channel): the up displacement counts as well, 9 channels and 3 in travel.
  CHECK(root_loss(y, x, -1).item() == doctest::Approx((10.0 + 9.0) / 36.0 + (0.25 + 0.5625) * 4.0 / 3.0));
}

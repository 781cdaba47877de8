// End-to-end: a two-layer critic trained with a WGAN-GP-style loss (double backward through the
// gradient penalty). The loss falls, the penalty's parameter gradient matches finite differences, and
// the same seed and thread count give bit-identical parameters.
#include <doctest/doctest.h>

#include <cmath>

#include "retarget/nn/autograd.h"
#include "retarget/nn/init.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/params.h"
#include "tests/nn/gradcheck.h"

namespace p2m::nn {
namespace {

constexpr int kIn = 4, kHidden = 16, kBatch = 32;

struct Critic {
  ParamStore store;
  Tensor w1, b1, w2, b2;
  explicit Critic(uint64_t seed) {
    w1 = store.add("w1", Shape{kHidden, kIn});
    b1 = store.add("b1", Shape{kHidden});
    w2 = store.add("w2", Shape{1, kHidden});
    b2 = store.add("b2", Shape{1});
    Rng r(seed);
    kaiming_uniform_(w1, kIn, r);
    bias_uniform_(b1, kIn, r);
    kaiming_uniform_(w2, kHidden, r);
    bias_uniform_(b2, kHidden, r);
  }
  Tensor operator()(const Tensor& x) const { return linear(leaky_relu(linear(x, w1, b1), 0.2f), w2, b2); }
};

// mean((|dD/dx (x_hat)| - 1)^2), the gradient taken with create_graph so the penalty is differentiable.
Tensor penalty(const Critic& d, const Tensor& real, const Tensor& fake, const Tensor& alpha) {
  Tensor x_hat = add(mul(alpha, real), mul(sub(Tensor::scalar(1.0f), alpha), fake)).detach();
  x_hat.set_requires_grad(true);
  Tensor g = grad({sum(d(x_hat))}, {x_hat}, true)[0];
  return mean(square(add_scalar(norm(g, 1, false, 1e-12f), -1.0f)));
}

struct Batch {
  Tensor real, fake, alpha;
};

Batch sample(Rng& r) {
  Batch b{Tensor::empty({kBatch, kIn}), Tensor::empty({kBatch, kIn}), Tensor::empty({kBatch, 1})};
  for (int64_t i = 0; i < b.real.numel(); ++i) {
    b.real.data()[i] = 1.0f + 0.5f * r.normal();
    b.fake.data()[i] = -1.0f + 0.5f * r.normal();
  }
  for (int i = 0; i < kBatch; ++i) b.alpha.data()[i] = r.uniform();
  return b;
}

Tensor critic_loss(const Critic& d, const Batch& b) {
  Tensor wasserstein = sub(mean(d(b.fake)), mean(d(b.real)));
  return add(wasserstein, mul_scalar(penalty(d, b.real, b.fake, b.alpha), 10.0f));
}

// Trains for `steps`; returns the losses of the first and the last 20 steps (averaged).
std::pair<double, double> train(Critic& d, int steps, uint64_t seed) {
  Rng r(seed);
  Adam adam(d.store, AdamOptions{1e-3f, 0.5f, 0.999f, 1e-8f});
  double first = 0, last = 0;
  for (int s = 0; s < steps; ++s) {
    Batch b = sample(r);
    d.store.zero_grad();
    Tensor loss = critic_loss(d, b);
    loss.backward();
    adam.step();
    if (s < 20) first += loss.item() / 20.0;
    if (s >= steps - 20) last += loss.item() / 20.0;
  }
  return {first, last};
}

TEST_CASE("a critic trained with a gradient penalty lowers its loss") {
  set_num_threads(1);
  Critic d(3);
  auto [first, last] = train(d, 300, 5);
  INFO("first " << first << " last " << last);
  // Means 2 apart per coordinate: the 1-Lipschitz optimum is about -2 * sqrt(4) = -4.
  CHECK(last < first - 1.5);
  CHECK(last < -2.0);
}

TEST_CASE("the penalty's parameter gradient matches finite differences") {
  set_num_threads(1);
  Critic d(7);
  Rng r(8);
  Batch b = sample(r);
  d.store.zero_grad();
  penalty(d, b.real, b.fake, b.alpha).backward();
  std::vector<float> analytic(d.store.grads(), d.store.grads() + d.store.size());
  const float h = 1e-3f;
  int failures = 0;
  for (int64_t i = 0; i < d.store.size(); ++i) {
    float keep = d.store.values()[i];
    d.store.values()[i] = keep + h;
    double up = penalty(d, b.real, b.fake, b.alpha).item();
    d.store.values()[i] = keep - h;
    double down = penalty(d, b.real, b.fake, b.alpha).item();
    d.store.values()[i] = keep;
    double numeric = (up - down) / (2.0 * h);
    if (std::fabs(numeric - analytic[i]) > 2e-3 + 1e-2 * std::fabs(numeric) && failures++ < 5)
      FAIL_CHECK("parameter element " << i << ": numeric " << numeric << ", analytic " << analytic[i]);
  }
  CHECK(failures == 0);
}

TEST_CASE("the same seed and thread count give bit-identical training") {
  for (int threads : {1, 2}) {
    set_num_threads(threads);
    Critic a(11), b(11);
    train(a, 30, 12);
    train(b, 30, 12);
    CHECK(std::equal(a.store.values(), a.store.values() + a.store.size(), b.store.values()));
  }
  set_num_threads(1);
}

}  // namespace
}  // namespace p2m::nn

// The training iteration: bit-identical reruns for a seed and thread count, and learning on a tiny
// synthetic problem (the no-gan variant pulls the end-effector losses down).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "retarget/iteration.h"
#include "retarget/nn/parallel.h"
#include "tests/reference_skeletons.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

using p2m::test::kDogParents;
using p2m::test::kTrexParents;
// A small quadruped: spine of 2, two legs of 2 + foot; the last joint is the velocity node.
const std::vector<int> kSmallParents = {-1, 0, 1, 0, 3, 4, 0, 6, 7, 0};

DomainInfo domain(const std::vector<int>& parents, std::vector<int> ee, float scale, nn::Rng& rng) {
  DomainInfo d;
  d.skeleton.parents.assign(parents.begin(), parents.end() - 1);
  const int j = static_cast<int>(d.skeleton.parents.size());
  for (int k = 0; k < 3 * j; ++k) d.skeleton.offsets.push_back(scale * (0.5f + rng.uniform()));
  d.skeleton.end_effectors = std::move(ee);
  d.mean = nn::Tensor::zeros(nn::Shape{(j + 1) * 6});
  d.std = nn::Tensor::ones(nn::Shape{(j + 1) * 6});
  d.chain_lengths = chain_lengths(d.skeleton);
  d.reference_positions = rest_positions(d.skeleton);
  return d;
}

// Smooth synthetic windows: per channel a sinusoid of random phase (so velocities are meaningful).
nn::Tensor smooth(int b, int c, int t, nn::Rng& rng, float amplitude) {
  nn::Tensor x = nn::Tensor::empty(nn::Shape{b, c, t});
  for (int i = 0; i < b * c; ++i) {
    const float phase = 6.283f * rng.uniform(), base = rng.normal();
    for (int k = 0; k < t; ++k) x.data()[i * t + k] = base + amplitude * std::sin(phase + 0.3f * k);
  }
  return x;
}

Batch make_batch(const std::vector<int>& sp, const std::vector<int>& tp, std::vector<int> ee_s, std::vector<int> ee_t,
                 int b, int t, nn::Rng& rng) {
  Batch batch;
  batch.source_info = domain(sp, std::move(ee_s), 1.0f, rng);
  batch.target_info = domain(tp, std::move(ee_t), 2.0f, rng);
  batch.feet = {0, 1};
  batch.source = smooth(b, static_cast<int>(sp.size()) * 6, t, rng, 0.5f);
  batch.target_poses = smooth(b, static_cast<int>(tp.size()) * 6, t, rng, 0.5f);
  batch.source_contacts = nn::Tensor::empty(nn::Shape{b, t, 2});
  for (int64_t i = 0; i < batch.source_contacts.numel(); ++i) batch.source_contacts.data()[i] = (i / 3) % 2;
  return batch;
}

std::vector<IterationLosses> run_three(int threads) {
  nn::set_num_threads(threads);
  nn::Rng rng(123);
  auto net = Networks::build(kDogParents, kTrexParents, ModelConfig{}, TrainConfig{}, rng);
  REQUIRE_MESSAGE(net, net.message());
  Batch batch = make_batch(kDogParents, kTrexParents, {19, 23, 5, 10, 15}, {19, 23, 7, 11, 15}, 2, 16, rng);
  HistoryPool pool(2, 0.5f);  // small, so that replacement happens within three iterations
  std::vector<IterationLosses> out;
  for (int i = 0; i < 3; ++i) out.push_back(train_iteration(**net, batch, pool, rng));
  nn::set_num_threads(1);
  return out;
}

}  // namespace

TEST_CASE("networks refuse skeletons that pool to different primal skeletons") {
  nn::Rng rng(1);
  auto net = Networks::build(kDogParents, kSmallParents, ModelConfig{}, TrainConfig{}, rng);
  REQUIRE_FALSE(net);
  CHECK(net.message().find("primal skeleton") != std::string::npos);
}

TEST_CASE("the same seed and thread count give bit-identical losses over three iterations") {
  for (int threads : {1, 2}) {
    const auto a = run_three(threads), b = run_three(threads);
    for (int i = 0; i < 3; ++i) {
      CHECK(std::memcmp(&a[i], &b[i], sizeof(IterationLosses)) == 0);
      CHECK(std::isfinite(a[i].generator_total));
      CHECK(std::isfinite(a[i].discriminator_motion_total));
    }
    CHECK(a[2].penalty_pose != a[0].penalty_pose);  // the critics did change between iterations
  }
}

TEST_CASE("every loss term of an iteration is reported and finite") {
  const auto l = run_three(1)[0];
  for (float v : {l.adversarial_pose, l.adversarial_motion, l.cycle, l.auto_encoding, l.ee_offset, l.ee_velocity,
                  l.contact, l.generator_total, l.critic_pose, l.penalty_pose, l.critic_motion, l.penalty_motion})
    CHECK(std::isfinite(v));
  CHECK(l.cycle > 0);
  CHECK(l.ee_offset > 0);
  CHECK(l.penalty_pose > 0);
  CHECK(l.penalty_motion > 0);
}

TEST_CASE("the no-gan variant reduces the end-effector losses on a tiny synthetic problem") {
  nn::set_num_threads(1);
  nn::Rng rng(5);
  TrainConfig train;
  train.learning_rate = 1e-3f;
  auto net = Networks::build(kSmallParents, kSmallParents, ModelConfig::for_variant(Variant::kNoGan), train, rng);
  REQUIRE_MESSAGE(net, net.message());
  Batch batch = make_batch(kSmallParents, kSmallParents, {5, 8, 2}, {5, 8, 2}, 4, 16, rng);
  HistoryPool pool;
  double first = 0, last = 0;
  for (int i = 0; i < 50; ++i) {
    const IterationLosses l = train_iteration(**net, batch, pool, rng);
    const double ee = 5.0 * l.ee_offset + 100.0 * l.ee_velocity;
    if (i < 5) first += ee / 5;
    if (i >= 45) last += ee / 5;
    CHECK(l.adversarial_pose == 0.0f);  // no critic in this variant
  }
  CHECK(last < 0.7 * first);
}

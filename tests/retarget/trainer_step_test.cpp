// The synchronous trainer: determinism for a seed and thread count, bit-identical resume, and a step that
// fails on NaN or divergence without changing anything.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "retarget/nn/parallel.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

using test::run_steps;

bool same_bits(const std::vector<LossRecord>& a, const std::vector<LossRecord>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].step != b[i].step || std::memcmp(&a[i].losses, &b[i].losses, sizeof(IterationLosses)) != 0) return false;
  return true;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("trainer steps count up and record every loss term") {
  auto t = test::make_trainer(test::tiny_inputs());
  CHECK(t->step_count() == 0);
  CHECK(t->can_train());
  run_steps(*t, 2);
  CHECK(t->step_count() == 2);
  REQUIRE(t->history().size() == 2);
  CHECK(t->history()[1].step == 2);
  const IterationLosses& l = t->last_losses().losses;
  CHECK(l.cycle > 0);
  CHECK(l.ee_offset > 0);
  CHECK(l.penalty_pose > 0);
  CHECK(l.penalty_motion > 0);
  CHECK(std::isfinite(l.generator_total));
}

void check_same_runs(int threads) {
  TrainerInputs in = test::tiny_inputs();
  in.train.threads = threads;
  auto a = test::make_trainer(in), b = test::make_trainer(in);
  CHECK(same_bits(run_steps(*a, 4), run_steps(*b, 4)));
  CHECK(same_bits(a->weights(), b->weights()));
  nn::set_num_threads(1);
}

void check_resume(int threads) {
  TrainerInputs in = test::tiny_inputs();
  in.train.threads = threads;
  auto straight = test::make_trainer(in);
  run_steps(*straight, 7);
  const std::string path = test::temp_path("trainer_resume_test_" + std::to_string(threads) + ".p2m");
  {
    auto first = test::make_trainer(in);
    run_steps(*first, 4);  // past the pool's capacity of 3: the restored pool must replace like the original
    const Status s = first->save(path);
    REQUIRE_MESSAGE(s, s.message());
  }
  auto resumed = Trainer::resume(path, in);
  REQUIRE_MESSAGE(resumed, resumed.message());
  CHECK((*resumed)->step_count() == 4);
  run_steps(**resumed, 3);
  CHECK(same_bits(straight->history(), (*resumed)->history()));
  CHECK(same_bits(straight->weights(), (*resumed)->weights()));
  std::remove(path.c_str());
  nn::set_num_threads(1);
}

TEST_CASE("the same seed on one thread gives identical losses and weights") { check_same_runs(1); }

TEST_CASE("the same seed on two threads gives identical losses and weights") { check_same_runs(2); }

TEST_CASE("a different seed gives different losses") {
  TrainerInputs in = test::tiny_inputs();
  auto a = test::make_trainer(in);
  in.train.seed = 8;
  auto b = test::make_trainer(in);
  CHECK_FALSE(same_bits(run_steps(*a, 2), run_steps(*b, 2)));
}

TEST_CASE("resume on one thread continues bit-identically to an uninterrupted run") { check_resume(1); }

TEST_CASE("resume on two threads continues bit-identically to an uninterrupted run") {
  check_resume(2);
}

TEST_CASE("a diverging step fails with a clear message and changes nothing") {
  TrainerInputs in = test::tiny_inputs();
  in.divergence_limit = 1e-3;  // every real loss is larger: the first step counts as divergence
  auto t = test::make_trainer(in);
  const std::vector<float> before = t->weights();
  const Status s = t->step();
  REQUIRE_FALSE(s);
  CHECK(s.message().find("diverged at step 1") != std::string::npos);
  CHECK(s.message().find("the weights of step 0 are kept") != std::string::npos);
  CHECK(t->step_count() == 0);
  CHECK(t->history().empty());
  CHECK(same_bits(before, t->weights()));
}

TEST_CASE("NaN during training stops the step and keeps the last good weights") {
  TrainerInputs in = test::tiny_inputs();
  in.train.learning_rate = 1e30f;  // the first Adam step throws every weight to ~1e30: overflow follows
  auto t = test::make_trainer(in);
  const std::vector<float> before = t->weights();
  Status s = t->step();
  for (int i = 0; i < 3 && s; ++i) s = t->step();
  REQUIRE_FALSE(s);
  CHECK(s.message().find("NaN") != std::string::npos);
  const int good = t->step_count();
  CHECK(t->history().size() == static_cast<size_t>(good));
  if (good == 0) CHECK(same_bits(before, t->weights()));
  // The rolled-back state retries the same numbers: it fails the same way again.
  const Status again = t->step();
  CHECK_FALSE(again);
  CHECK(t->step_count() == good);
}

TEST_CASE("frame-level and no-gan variants train on the same data") {
  for (Variant v : {Variant::kFrameLevel, Variant::kNoGan}) {
    auto t = test::make_trainer(test::tiny_inputs(v));
    run_steps(*t, 2);
    const IterationLosses& l = t->last_losses().losses;
    CHECK(std::isfinite(l.generator_total));
    if (v == Variant::kNoGan) CHECK(l.discriminator_pose_total == 0.0f);
    if (v == Variant::kFrameLevel) CHECK(l.ee_velocity == 0.0f);
  }
}

// The learning rate's schedule: its values by hand, and what it does to real training steps (an Adam step
// moves each weight by the rate times a factor of the gradients alone, so halving the rate halves the move).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "retarget/learning_rate.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

TrainConfig linear(float rate, int budget) {
  TrainConfig t;
  t.learning_rate = rate;
  t.learning_rate_schedule = LearningRateSchedule::kLinearDecay;
  t.schedule_steps = budget;
  return t;
}

std::vector<float> steps_then_weights(Trainer& t, int n) {
  test::run_steps(t, n);
  return t.weights();
}

// Sum of |b - a| over every weight, the size of the moves between two snapshots.
double moved(const std::vector<float>& a, const std::vector<float>& b) {
  REQUIRE(a.size() == b.size());
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += std::fabs(double(b[i]) - double(a[i]));
  return s;
}

TrainerInputs decaying_inputs(int budget) {
  TrainerInputs in = test::tiny_inputs();
  in.train.learning_rate = 1e-3f;
  in.train.learning_rate_schedule = LearningRateSchedule::kLinearDecay;
  in.train.schedule_steps = budget;
  return in;
}

}  // namespace

TEST_CASE("a constant rate is the same at every step") {
  TrainConfig t;
  t.learning_rate = 3e-4f;
  for (int64_t k : {0, 1, 1199, 1200, 100000}) CHECK(learning_rate_at(t, k) == 3e-4f);
}

TEST_CASE("a linear rate falls from the first step's to zero at the end of the budget") {
  const TrainConfig t = linear(1e-3f, 4);
  CHECK(learning_rate_at(t, 0) == doctest::Approx(1e-3));
  CHECK(learning_rate_at(t, 1) == doctest::Approx(0.75e-3));
  CHECK(learning_rate_at(t, 3) == doctest::Approx(0.25e-3));  // the budget's last step still moves
  CHECK(learning_rate_at(t, 4) == 0.0f);
  CHECK(learning_rate_at(t, 9) == 0.0f);  // past the budget: never negative
}

TEST_CASE("a decaying run's second step moves the weights half as far as a constant run's") {
  // Budget 2: step 1 at the full rate (both runs then hold the same weights, gradients and Adam moments),
  // step 2 at half of it, step 3 past the budget at zero.
  TrainerInputs constant = decaying_inputs(2);
  constant.train.learning_rate_schedule = LearningRateSchedule::kConstant;
  auto c = test::make_trainer(constant), d = test::make_trainer(decaying_inputs(2));
  const std::vector<float> c1 = steps_then_weights(*c, 1), d1 = steps_then_weights(*d, 1);
  CHECK(moved(c1, d1) == 0.0);
  const std::vector<float> c2 = steps_then_weights(*c, 1), d2 = steps_then_weights(*d, 1);
  CHECK(moved(d1, d2) == doctest::Approx(0.5 * moved(c1, c2)).epsilon(1e-3));
  CHECK(moved(d2, steps_then_weights(*d, 1)) == 0.0);
}

TEST_CASE("resumed for a larger budget, a decaying rate moves the weights again; the schedule is in the file") {
  const std::string path = test::temp_path("learning_rate_resume_test.p2m");
  {
    auto t = test::make_trainer(decaying_inputs(2));
    steps_then_weights(*t, 2);
    REQUIRE(t->save(path));
  }
  auto same = Trainer::resume(path, decaying_inputs(2));
  REQUIRE_MESSAGE(same, same.message());
  CHECK((*same)->train_config().learning_rate_schedule == LearningRateSchedule::kLinearDecay);
  CHECK((*same)->train_config().schedule_steps == 2);
  const std::vector<float> before = (*same)->weights();
  CHECK(moved(before, steps_then_weights(**same, 1)) == 0.0);  // budget spent: the rate is zero

  auto longer = Trainer::resume(path, decaying_inputs(4));  // step 3 of 4: half the first step's rate
  REQUIRE_MESSAGE(longer, longer.message());
  CHECK((*longer)->train_config().schedule_steps == 4);
  CHECK(moved(before, steps_then_weights(**longer, 1)) > 0.0);
  std::remove(path.c_str());
}

TEST_CASE("a decaying rate without a budget is refused before training") {
  TrainerInputs in = decaying_inputs(0);
  auto t = Trainer::create(std::move(in));
  REQUIRE_FALSE(t);
  CHECK(t.message().find("a decaying learning rate needs the run's budget") != std::string::npos);
}

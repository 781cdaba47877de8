// The training worker: runs a trainer to its budget on its own thread, publishes immutable snapshots with
// the loss history and a preview, obeys pause and stop between steps, and trains exactly like step().
#include <doctest/doctest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "retarget/nn/parallel.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

// Waits (yielding, no sleeps) until the worker publishes a snapshot that satisfies `done`.
template <class F>
std::shared_ptr<const TrainingSnapshot> wait_for(const TrainingWorker& w, F done) {
  for (;;) {
    auto s = w.latest();
    if (done(*s)) return s;
    std::this_thread::yield();
  }
}

// A trainer stepped directly three times, and a worker set up for the same three steps without
// previews: the references for "the worker trains exactly like step()".
std::unique_ptr<Trainer> three_direct_steps() {
  auto direct = test::make_trainer(test::tiny_inputs());
  for (int i = 0; i < 3; ++i) REQUIRE(direct->step());
  return direct;
}
WorkerOptions three_steps_without_previews() {
  WorkerOptions o;
  o.total_steps = 3;
  o.preview_every = 0;
  return o;
}
void check_same_losses(const TrainingSnapshot& s, const Trainer& direct) {
  REQUIRE(s.history.size() == 3);
  for (int i = 0; i < 3; ++i)
    CHECK(std::memcmp(&s.history[i].losses, &direct.history()[i].losses, sizeof(IterationLosses)) == 0);
}

}  // namespace

TEST_CASE("the worker trains to its budget and publishes history, rate and a preview") {
  WorkerOptions o;
  o.total_steps = 3;
  o.preview_every = 2;
  TrainingWorker w(test::make_trainer(test::tiny_inputs()), o);
  CHECK(w.latest()->state == TrainingState::kIdle);
  w.start();
  w.join();
  auto s = w.latest();
  CHECK(s->state == TrainingState::kFinished);
  CHECK(s->step == 3);
  CHECK(s->total_steps == 3);
  REQUIRE(s->history.size() == 3);
  CHECK(s->history.back().step == 3);
  CHECK(s->steps_per_s > 0);
  REQUIRE(s->preview);
  CHECK(s->preview_step == 3);
  CHECK(s->preview->skeleton.joint_count() == test::sample_clip("trex_poses.bvh").skeleton.joint_count());
  REQUIRE(s->preview_source);
  CHECK(s->preview_source->skeleton.name(0) == "Hips");
}

TEST_CASE("the worker's run gives the same losses as stepping the trainer directly") {
  const auto direct = three_direct_steps();
  TrainingWorker w(test::make_trainer(test::tiny_inputs()), three_steps_without_previews());
  w.start();
  w.join();
  auto s = w.latest();
  check_same_losses(*s, *direct);
  CHECK_FALSE(s->preview);  // previews were off
  auto t = w.take_trainer();
  REQUIRE(t);
  CHECK(t->step_count() == 3);
}

TEST_CASE("the worker's thread waits for a GUI's ComputeHold and still trains the same losses") {
  const auto direct = three_direct_steps();
  TrainingWorker w(test::make_trainer(test::tiny_inputs()), three_steps_without_previews());
  const int64_t waits_before = nn::hold_waits();
  {
    nn::ComputeHold hold;  // held from before the first step: the worker's first parallel op waits
    w.start();
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (nn::hold_waits() == waits_before && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    CHECK(nn::hold_waits() > waits_before);
  }
  w.join();
  auto s = w.latest();
  CHECK(s->state == TrainingState::kFinished);
  check_same_losses(*s, *direct);
}

TEST_CASE("a paused worker stops stepping until resumed, and a stop ends the run early") {
  WorkerOptions o;
  o.total_steps = 1000000;
  o.preview_every = 0;
  TrainingWorker w(test::make_trainer(test::tiny_inputs()), o);
  w.pause();  // before start: the run pauses before its first step
  w.start();
  auto paused = wait_for(w, [](const TrainingSnapshot& s) { return s.state == TrainingState::kPaused; });
  CHECK(paused->step == 0);
  CHECK(w.latest()->step == 0);  // still nothing while paused
  w.resume();
  wait_for(w, [](const TrainingSnapshot& s) { return s.state == TrainingState::kRunning && s.step >= 2; });
  w.request_stop();
  w.join();
  auto s = w.latest();
  CHECK(s->state == TrainingState::kStopped);
  CHECK(s->step >= 2);
  CHECK(s->step < 1000000);
  CHECK(s->history.size() == static_cast<size_t>(s->step));
}

TEST_CASE("a failing step ends the run as failed with the trainer's message") {
  TrainerInputs in = test::tiny_inputs();
  in.divergence_limit = 1e-3;
  WorkerOptions o;
  o.total_steps = 5;
  TrainingWorker w(test::make_trainer(in), o);
  w.start();
  w.join();
  auto s = w.latest();
  CHECK(s->state == TrainingState::kFailed);
  CHECK(s->message.find("diverged at step 1") != std::string::npos);
  CHECK(s->step == 0);
}

TEST_CASE("the worker writes checkpoints that resume where it stopped") {
  const std::string path = test::temp_path("trainer_worker_checkpoint.p2m");
  WorkerOptions o;
  o.total_steps = 2;
  o.preview_every = 0;
  o.checkpoint_path = path;
  o.checkpoint_every = 1;
  TrainingWorker w(test::make_trainer(test::tiny_inputs()), o);
  w.start();
  w.join();
  CHECK(w.latest()->checkpoint_message.find("saved step 2") == 0);
  auto r = Trainer::resume(path, test::tiny_inputs());
  REQUIRE_MESSAGE(r, r.message());
  CHECK((*r)->step_count() == 2);
  std::remove(path.c_str());
}

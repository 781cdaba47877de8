// The training worker as the studio uses it, for ThreadSanitizer: start, pause, resume and stop
// while another thread reads snapshots, as the GUI thread does every frame. Waiting is bounded
// polling on published state, never a timed sleep.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "engine/clip_io.h"
#include "retarget/trainer.h"
#include "tests/test_paths.h"

using namespace p2m;
using retarget::TrainingState;

namespace {

std::unique_ptr<retarget::Trainer> small_trainer() {
  retarget::TrainerInputs in;
  auto source = engine::load_clip(test::shared_data("dog/D1_010_KAN01_002.bvh"));
  REQUIRE(source);
  in.source_clips.push_back(std::move(*source));
  auto poses = engine::load_pose_sources(test::source_path("samples/trex_poses.bvh"));
  REQUIRE(poses);
  in.target_poses = std::move(*poses);
  in.train.batch_size = 2;
  in.train.window = 16;
  in.train.threads = 1;
  auto t = retarget::Trainer::create(std::move(in));
  REQUIRE_MESSAGE(t, t.message());
  return std::move(*t);
}

template <class Pred>
std::shared_ptr<const retarget::TrainingSnapshot> wait_for(const retarget::TrainingWorker& w, Pred pred) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    auto s = w.latest();
    if (s && pred(*s)) return s;
    if (std::chrono::steady_clock::now() - start > std::chrono::minutes(10)) return nullptr;
    std::this_thread::yield();
  }
}

}  // namespace

TEST_CASE("worker: pause, resume and stop while another thread reads snapshots") {
  retarget::WorkerOptions options;
  options.total_steps = 1000000;
  options.preview_every = 1;  // previews every step: the reader sees clips being published
  retarget::TrainingWorker worker(small_trainer(), options);

  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, bad{0};
  std::thread reader([&] {
    int last_step = 0;
    while (!done.load()) {
      auto s = worker.latest();
      if (!s) continue;
      // Snapshots are complete and never go back in time.
      if (s->step < last_step || static_cast<int>(s->history.size()) != s->step) ++bad;
      if (s->preview && s->preview->motion.frame_count() < 1) ++bad;
      last_step = s->step;
      ++reads;
      std::this_thread::yield();
    }
  });

  worker.start();
  REQUIRE(wait_for(worker, [](const auto& s) { return s.step >= 1; }));
  worker.pause();
  auto paused = wait_for(worker, [](const auto& s) { return s.state == TrainingState::kPaused; });
  REQUIRE(paused);
  // Paused means waiting on the condition variable: later snapshots keep the step.
  for (int i = 0; i < 1000; ++i) CHECK(worker.latest()->step == paused->step);
  worker.resume();
  REQUIRE(wait_for(worker, [&](const auto& s) { return s.step > paused->step; }));
  worker.request_stop();
  worker.join();
  done = true;
  reader.join();

  const auto last = worker.latest();
  CHECK(last->state == TrainingState::kStopped);
  CHECK(last->step > paused->step);
  CHECK(reads.load() > 0);
  CHECK(bad.load() == 0);
  auto trainer = worker.take_trainer();
  REQUIRE(trainer);
  CHECK(trainer->step_count() == last->step);
}

TEST_CASE("worker: the destructor stops and joins a running worker") {
  retarget::WorkerOptions options;
  options.total_steps = 1000000;
  options.preview_every = 0;
  auto worker = std::make_unique<retarget::TrainingWorker>(small_trainer(), options);
  worker->start();
  REQUIRE(wait_for(*worker, [](const auto& s) { return s.step >= 1; }));
  worker.reset();  // must return (stop + join), not hang or crash
  CHECK(worker == nullptr);
}

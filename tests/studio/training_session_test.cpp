// The studio's training session on the real worker: a short run to the end with live losses and
// a preview, pause/stop, save and load, and the errors of bad requests. Small batches and windows
// keep it quick; waiting is a bounded poll loop, never a timed sleep.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <unistd.h>

#include "app/studio/studio.h"
#include "tests/test_paths.h"

using namespace p2m::studio;

namespace {

Settings quick_settings(int steps) {
  Settings s;
  s.train_steps = steps;
  s.compute_threads = 1;
  s.batch_size = 2;
  s.window = 16;
  s.preview_every = 2;
  return s;
}

// Polls like the GUI does until the session is no longer busy (bounded: a hung worker fails).
bool run_until_idle(Studio& s, double limit_s = 600) {
  const auto start = std::chrono::steady_clock::now();
  while (s.training.busy() || s.preview_pending()) {
    s.update(1.0 / 60.0);
    std::this_thread::yield();
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > limit_s) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("a short run finishes with one loss record per step and a retargeted preview") {
  Studio s{quick_settings(3)};
  REQUIRE(s.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  REQUIRE(s.open_target(p2m::test::source_path("samples/trex_poses.bvh")));
  REQUIRE(s.start_training());
  CHECK(s.training.state() == SessionState::kPreparing);  // start returns before the trainer is built
  REQUIRE(run_until_idle(s));
  INFO(s.training.message());
  CHECK(s.training.state() == SessionState::kFinished);
  CHECK(s.training.step() == 3);
  CHECK(s.training.losses().steps == std::vector<int>{1, 2, 3});
  for (const auto& term : s.training.losses().values) CHECK(term.size() == 3);
  REQUIRE(s.preview);
  CHECK(s.preview->clip->skeleton.joint_count() == s.target->view.clip->skeleton.joint_count());
  CHECK(s.view(Side::kTarget) == &*s.preview);
  // The strips now carry target rows resampled to the source's frames.
  REQUIRE_FALSE(s.strips.target.empty());
  CHECK(s.strips.target[0].size() == static_cast<size_t>(s.strips.frames));
  CHECK(s.training.has_trainer());
}

TEST_CASE("a finished run saves a model that loads back and retargets the source") {
  Studio s{quick_settings(2)};
  REQUIRE(s.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  REQUIRE(s.open_target(p2m::test::source_path("samples/trex_poses.bvh")));
  REQUIRE(s.start_training());
  REQUIRE(run_until_idle(s));
  const std::string path = (std::filesystem::temp_directory_path() / ("studio_model_" + std::to_string(::getpid()) + ".p2m")).string();
  REQUIRE(s.save_model(path));
  const std::string bvh = path + ".bvh";
  CHECK(s.export_retargeted(bvh));
  CHECK(std::filesystem::file_size(bvh) > 100);

  Studio t{quick_settings(2)};
  REQUIRE(t.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  REQUIRE(t.load_model(path));
  CHECK(t.training.state() == SessionState::kModelLoaded);
  CHECK(t.training.step() == 2);
  CHECK(t.training.losses().steps.size() == 2);
  CHECK(t.preview);
  std::filesystem::remove(path);
  std::filesystem::remove(bvh);
}

TEST_CASE("stop ends a long run early and the trainer comes back") {
  Studio s{quick_settings(100000)};
  REQUIRE(s.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  REQUIRE(s.open_target(p2m::test::source_path("samples/trex_poses.bvh")));
  REQUIRE(s.start_training());
  // Wait for the first step so the stop lands on a running worker.
  for (int i = 0; i < 100000000 && s.training.step() < 1 && s.training.busy(); ++i) s.update(0), std::this_thread::yield();
  s.training.pause();
  s.training.resume();
  s.training.stop();
  REQUIRE(run_until_idle(s));
  CHECK(s.training.state() == SessionState::kStopped);
  CHECK(s.training.step() < 100000);
  CHECK(s.training.has_trainer());
}

TEST_CASE("shutdown during preparation joins cleanly") {
  Studio s{quick_settings(5)};
  REQUIRE(s.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  REQUIRE(s.open_target(p2m::test::source_path("samples/trex_poses.bvh")));
  REQUIRE(s.start_training());
  s.shutdown();
  CHECK_FALSE(s.training.busy());
}


TEST_CASE("training without a target is a log error") {
  Studio s{quick_settings(3)};
  REQUIRE(s.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  CHECK_FALSE(s.start_training());
  CHECK(s.log.entries().back().text.find("target") != std::string::npos);
  CHECK_FALSE(s.training.busy());
}

TEST_CASE("saving with no model is a log error") {
  Studio s{quick_settings(3)};
  CHECK_FALSE(s.save_model("/tmp/none.p2m"));
  CHECK(s.log.error_count() == 1);
}

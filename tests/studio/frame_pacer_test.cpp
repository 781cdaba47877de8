// When the studio draws (FramePacer, screen_state): pure logic, hand-checked cases.
#include <doctest/doctest.h>

#include "app/studio/frame_pacer.h"
#include "app/studio/studio.h"
#include "tests/test_paths.h"

using namespace p2m::studio;

TEST_CASE("the pacer draws the first frame, then only when the screen state changes or input came") {
  FramePacer p;
  ScreenState s;
  CHECK(p.should_draw(s, false));
  CHECK_FALSE(p.should_draw(s, false));
  s.source_frame = 3;
  CHECK(p.should_draw(s, false));
  CHECK_FALSE(p.should_draw(s, false));
  // Input: that frame and two more, for ImGui's hover and focus to settle, then quiet again.
  CHECK(p.should_draw(s, true));
  CHECK(p.should_draw(s, false));
  CHECK(p.should_draw(s, false));
  CHECK_FALSE(p.should_draw(s, false));
}

TEST_CASE("the pacer waits to the next 60 Hz slot while something moves, and idles otherwise") {
  FramePacer p(60);
  ScreenState s;
  p.should_draw(s, false);
  p.begin_turn(10.0);
  CHECK(p.wait_s(10.0, true) == doctest::Approx(1.0 / 60));
  CHECK(p.wait_s(10.01, true) == doctest::Approx(1.0 / 60 - 0.01));
  CHECK(p.wait_s(10.5, true) == 0);  // late: the next turn is now
  CHECK(p.wait_s(10.0, false, 0.5) == 0.5);
}

TEST_CASE("screen_state follows the playback frame, not the time between two frames") {
  Studio studio{Settings{}};
  REQUIRE(studio.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  studio.playback.pause();
  studio.playback.seek_frame(10);
  const ScreenState a = screen_state(studio);
  CHECK(a.source_frame == 10);
  studio.playback.play();
  studio.playback.advance(0.1 / studio.playback.fps());  // a tenth of a frame later
  CHECK(screen_state(studio) == a);
  studio.playback.advance(1.0 / studio.playback.fps());
  CHECK_FALSE(screen_state(studio) == a);
  const ScreenState b = screen_state(studio);
  studio.log.info("a new line");
  CHECK_FALSE(screen_state(studio) == b);
}

TEST_CASE("while training, a slow frame is followed by enough idle time to keep the UI's duty cycle") {
  FramePacer p(60);
  ScreenState s;
  REQUIRE(p.should_draw(s, false, 0.0));
  p.drew(0.0, 0.09, /*sharing_with_training=*/true);  // a 90 ms frame
  s.source_frame = 1;
  const double next = 0.09 / FramePacer::kTrainingDuty;
  CHECK_FALSE(p.should_draw(s, false, next - 0.01));  // the change waits ...
  p.begin_turn(next - 0.01);
  CHECK(p.wait_s(next - 0.01, true) >= 0.01);
  CHECK(p.should_draw(s, false, next));  // ... and is drawn once the budget allows
  // Without training the budget does not apply.
  p.drew(1.0, 1.09, false);
  s.source_frame = 2;
  CHECK(p.should_draw(s, false, 1.1));
}

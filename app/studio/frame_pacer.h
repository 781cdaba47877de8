// When the studio draws: at most 60 frames a second, and only when what it shows changed (input,
// the playback frame, a training snapshot, a load's progress, the log). On 2 cores every frame
// llvmpipe rasterises is taken from the training threads, so an unchanged frame is not drawn.
#pragma once

#include <cstddef>

namespace p2m::studio {

class Studio;

// What the screen depends on besides input; a frame is drawn when it differs from the last one.
struct ScreenState {
  int source_frame = -1, target_frame = -1;
  int training_state = 0, training_step = 0, preview_step = -1;
  std::size_t log_size = 0;
  int loads = 0, load_permille = 0;
  bool operator==(const ScreenState&) const = default;
};
ScreenState screen_state(const Studio& studio);
// Playback, training or a load moves the screen by itself (the loop wakes at the frame rate).
bool animating(const Studio& studio);

class FramePacer {
 public:
  explicit FramePacer(double max_fps = 60) : interval_s_(1.0 / max_fps) {}
  // Whether to draw this turn of the loop; input makes ImGui need a few frames to settle.
  // A change that arrives before the frame budget allows (see drew) is drawn a turn later.
  bool should_draw(const ScreenState& state, bool input, double now_s = 0);
  // A frame was drawn from start_s to end_s. While training runs, the next one waits so that
  // drawing takes at most kTrainingDuty of the wall time. A frame holds the cores
  // (nn::ComputeHold: the training waits while it draws), so its whole wall time is the
  // training's loss, and the hand-offs and the caches the frame evicts cost a few points more: a
  // fifth keeps the training above three quarters of its speed alone (issue 15's bound; a quarter
  // measured 72-73 % on an AVX-512 host in session 15). A frame that took 100 ms on a loaded
  // machine is followed by 400 ms of sleep.
  void drew(double start_s, double end_s, bool sharing_with_training);
  static constexpr double kTrainingDuty = 0.2;
  // A turn of the loop starts (after its wait): turns are at least one frame slot apart.
  void begin_turn(double now_s) { last_turn_s_ = now_s; }
  // How long to wait for events before the next turn: to the next frame slot while something
  // moves (or ImGui settles), else idle_s (events still wake the loop at once).
  double wait_s(double now_s, bool moving, double idle_s = 0.5) const;
  double interval_s() const { return interval_s_; }

 private:
  // ImGui shows the effect of an input one or two frames later (hover, focus, popups): the
  // input's frame and kSettleFrames - 1 more are drawn.
  static constexpr int kSettleFrames = 3;
  double interval_s_;
  double last_turn_s_ = -1e30;
  double next_allowed_s_ = -1e30;
  ScreenState last_;
  bool drawn_once_ = false;
  int settle_ = 0;
};

}  // namespace p2m::studio

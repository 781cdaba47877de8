// Playback clock arithmetic. Time is kept in seconds so a speed change never jumps frames.
#include "app/studio/playback.h"

#include <algorithm>
#include <cmath>

namespace p2m::studio {

void Playback::set_clip(int frame_count, double fps) {
  const bool same = frame_count == frame_count_;
  frame_count_ = std::max(0, frame_count);
  fps_ = fps > 0 ? fps : 30.0;
  if (!same) time_s_ = 0;
  if (frame_count_ <= 1) playing_ = false;
}

void Playback::advance(double dt_s) {
  if (!playing_ || frame_count_ <= 1) return;
  time_s_ += dt_s * std::clamp(speed, 0.05, 8.0);
  const double d = duration_s();
  if (time_s_ < d) return;
  if (loop) {
    time_s_ = std::fmod(time_s_, d);
  } else {
    time_s_ = (frame_count_ - 1) / fps_;
    playing_ = false;
  }
}

void Playback::step(int frames) {
  playing_ = false;
  if (frame_count_ == 0) return;
  int f = frame() + frames;
  if (loop) f = ((f % frame_count_) + frame_count_) % frame_count_;
  seek_frame(f);
}

void Playback::seek_frame(int frame) {
  if (frame_count_ == 0) return;
  frame = std::clamp(frame, 0, frame_count_ - 1);
  // The middle of the frame, so floating error never rounds down to the previous one.
  time_s_ = (frame + 0.5) / fps_;
}

int Playback::frame() const {
  if (frame_count_ == 0) return 0;
  return std::clamp(static_cast<int>(std::floor(time_s_ * fps_)), 0, frame_count_ - 1);
}

}  // namespace p2m::studio

// The timeline's clock: play/pause, scrub, loop, speed and frame steps over the source clip.
// Pure logic (no UI), so the GUI and tests drive it the same way.
#pragma once

namespace p2m::studio {

class Playback {
 public:
  // A clip of `frame_count` frames at `fps`; keeps the time when the clip is the same length.
  void set_clip(int frame_count, double fps);
  int frame_count() const { return frame_count_; }
  double fps() const { return fps_; }
  double duration_s() const { return frame_count_ > 0 ? frame_count_ / fps_ : 0.0; }

  // Moves the clock by dt_s wall seconds times the speed when playing. At the end it wraps
  // (loop) or stops on the last frame.
  void advance(double dt_s);
  void play() { playing_ = frame_count_ > 1; }
  void pause() { playing_ = false; }
  void toggle() { playing_ ? pause() : play(); }
  void step(int frames);        // pauses, then moves by whole frames (wrapping when looping)
  void seek_frame(int frame);   // clamps to the clip

  int frame() const;            // the frame shown now
  double time_s() const { return time_s_; }
  bool playing() const { return playing_; }
  bool loop = true;
  double speed = 1.0;           // 0.05 .. 8

 private:
  int frame_count_ = 0;
  double fps_ = 30;
  double time_s_ = 0;
  bool playing_ = false;
};

}  // namespace p2m::studio

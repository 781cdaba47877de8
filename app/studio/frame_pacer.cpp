// FramePacer: a comparison of the screen's inputs and a frame-slot clock; no GL, no ImGui.
#include "app/studio/frame_pacer.h"

#include <algorithm>
#include <cmath>

#include "app/studio/studio.h"

namespace p2m::studio {

ScreenState screen_state(const Studio& s) {
  ScreenState st;
  if (s.view(Side::kSource)) st.source_frame = s.playback.frame();
  if (const ClipView* v = s.view(Side::kTarget)) st.target_frame = frame_of(*v, s.playback.time_s());
  st.training_state = static_cast<int>(s.training.state());
  st.training_step = s.training.step();
  st.preview_step = s.training.preview_step();
  st.log_size = s.log.added() + s.log.entries().size();  // a new line, or Clear
  st.loads = static_cast<int>(s.loads().size());
  for (const auto& l : s.loads()) st.load_permille += static_cast<int>(std::lround(1000.0 * l->fraction()));
  return st;
}

bool animating(const Studio& s) { return s.playback.playing() || s.training.busy() || s.loading(); }

bool FramePacer::should_draw(const ScreenState& state, bool input, double now_s) {
  if (input) settle_ = kSettleFrames;
  const bool changed = !drawn_once_ || !(state == last_);
  if (!changed && settle_ == 0) return false;
  if (now_s < next_allowed_s_) return false;  // still pending: last_ keeps the old state
  if (settle_ > 0) --settle_;
  last_ = state;
  drawn_once_ = true;
  return true;
}

void FramePacer::drew(double start_s, double end_s, bool sharing_with_training) {
  const double work = std::max(0.0, end_s - start_s);
  next_allowed_s_ = sharing_with_training ? start_s + work / kTrainingDuty : -1e30;
}

double FramePacer::wait_s(double now_s, bool moving, double idle_s) const {
  if (!moving && settle_ == 0) return idle_s;
  return std::max({0.0, last_turn_s_ + interval_s_ - now_s, next_allowed_s_ - now_s});
}

}  // namespace p2m::studio

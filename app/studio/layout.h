// The studio's fixed, docked-looking layout: files/pairing/log left, the two viewports centre,
// the inspector right, timeline + contact strips and training/loss curves along the bottom.
// Pure arithmetic, so headless pixel tests know where every panel's title bar is.
#pragma once

namespace p2m::studio {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(float px, float py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

struct Layout {
  Rect files, pairing, log;   // the left column, top to bottom
  Rect viewports;             // source | target
  Rect inspector;
  Rect timeline, training;    // the bottom row, left to right
};

// Panel sizes (pixels) are clamped so every panel keeps a usable size in any window.
Layout compute_layout(float display_w, float display_h, float menu_h, int left_w, int right_w, int bottom_h);

}  // namespace p2m::studio

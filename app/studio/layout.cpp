// Layout arithmetic: clamp the three sizes, then cut the window into the seven panels.
#include "app/studio/layout.h"

#include <algorithm>

namespace p2m::studio {

Layout compute_layout(float display_w, float display_h, float menu_h, int left_w, int right_w, int bottom_h) {
  const float w = std::max(display_w, 320.0f), h = std::max(display_h - menu_h, 200.0f);
  const float left = std::clamp(static_cast<float>(left_w), 120.0f, w * 0.35f);
  const float right = std::clamp(static_cast<float>(right_w), 120.0f, w * 0.35f);
  const float bottom = std::clamp(static_cast<float>(bottom_h), 100.0f, h * 0.5f);
  const float centre = w - left - right;
  Layout l;
  const float top = menu_h;
  // Left column: files get 36%, pairing 38%, the log the rest.
  const float files_h = h * 0.36f, pairing_h = h * 0.38f;
  l.files = {0, top, left, files_h};
  l.pairing = {0, top + files_h, left, pairing_h};
  l.log = {0, top + files_h + pairing_h, left, h - files_h - pairing_h};
  l.viewports = {left, top, centre, h - bottom};
  l.inspector = {left + centre, top, right, h - bottom};
  // The timeline sits under the viewports; training takes the rest, under the inspector and a bit more.
  const float timeline_w = std::max(centre * 0.62f, (w - left) * 0.5f);
  l.timeline = {left, top + h - bottom, timeline_w, bottom};
  l.training = {left + timeline_w, top + h - bottom, w - left - timeline_w, bottom};
  return l;
}

}  // namespace p2m::studio

// Where the UI is drawn so that it keeps its pixels between frames, letting a frame redraw only
// its damaged rectangles: on software GL (llvmpipe: OSMesa's buffer, or Xlib/drisw's client-side
// back buffer, copied to the window on swap) framebuffer 0 itself; elsewhere (a GPU, whose back
// buffers rotate and are undefined after a swap) an FBO copied to the window with one blit.
// The blit costs ~8 ms of CPU at 1600x900 on llvmpipe, which is why software GL skips it.
#pragma once

#include <memory>

#include "engine/status.h"

namespace p2m::studio {

class UiCanvas {
 public:
  // direct: draw into framebuffer 0 (its pixels survive a swap); else into an FBO.
  explicit UiCanvas(bool direct = false);
  UiCanvas(UiCanvas&&) noexcept;
  UiCanvas& operator=(UiCanvas&&) noexcept;
  ~UiCanvas();  // with the context current

  // Binds the canvas for drawing, (re)allocating it at width x height; `resized` says its
  // pixels were lost (draw everything).
  Status bind(int width, int height, bool* resized);
  // Copies the canvas into framebuffer 0 (the window's or OSMesa's) and leaves that bound.
  void present();
  bool direct() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2m::studio

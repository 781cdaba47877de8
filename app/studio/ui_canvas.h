// The UI's own colour buffer (a framebuffer object that keeps its pixels between frames), so a
// frame redraws only its damaged rectangles and then copies the whole picture to the window,
// whose back buffer is undefined after a swap.
#pragma once

#include <memory>

#include "engine/status.h"

namespace p2m::studio {

class UiCanvas {
 public:
  UiCanvas();
  UiCanvas(UiCanvas&&) noexcept;
  UiCanvas& operator=(UiCanvas&&) noexcept;
  ~UiCanvas();  // with the context current

  // Binds the canvas for drawing, (re)allocating it at width x height; `resized` says its
  // pixels were lost (draw everything).
  Status bind(int width, int height, bool* resized);
  // Copies the canvas into framebuffer 0 (the window's or OSMesa's) and leaves that bound.
  void present();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2m::studio

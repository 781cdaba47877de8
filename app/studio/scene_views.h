// Draws the two 3D viewports (source | target) of the studio into their textures with one
// engine/render Renderer: scene per frame from the playback clock, camera framed on load.
#pragma once

#include "app/studio/studio.h"
#include "app/studio/viewport.h"
#include "engine/render/renderer.h"

namespace p2m::studio {

struct ViewportRequest {  // what the viewport panel asked for this frame
  int width = 0, height = 0;
};

class SceneViews {
 public:
  static Result<SceneViews> create();  // with the context current and GL loaded
  // Texture names for the panel (stable), per side.
  unsigned texture(int side) { return targets_[side].texture(); }
  Status render(Studio& studio, const ViewportRequest requests[2]);

 private:
  SceneViews(render::Renderer r) : renderer_(std::move(r)) {}
  render::Renderer renderer_;
  ViewportTarget targets_[2];
  // The layout of the last track per side, so a whole clip stays framed on one stage.
  const render::ClipTrack* laid_out_[2] = {nullptr, nullptr};
  render::Layout layout_[2];
};

}  // namespace p2m::studio

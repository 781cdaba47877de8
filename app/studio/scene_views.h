// Draws the two 3D viewports (source | target) of the studio into their textures with one
// engine/render Renderer: scene per frame from the playback clock, camera framed on load.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "app/studio/studio.h"
#include "app/studio/ui_blit.h"
#include "app/studio/viewport.h"
#include "engine/render/renderer.h"

namespace p2m::studio {

struct ViewportRequest {  // what the viewport panel asked for this frame
  int width = 0, height = 0;
};

class SceneViews {
 public:
  // With the context current and GL loaded. top_down and bgra: textures with the rows and the
  // channel order of framebuffer 0, where the driver can, so copying them there is a plain copy.
  static Result<SceneViews> create(bool top_down, bool bgra);
  bool top_down() const { return targets_[0].top_down(); }
  // Texture names for the panel (stable), per side.
  unsigned texture(int side) { return targets_[side].texture(); }
  // Where a side's picture can be copied from (the renderer clears to an opaque background).
  BlitSource blit_source(int side) const {
    return {targets_[side].framebuffer(), targets_[side].width(), targets_[side].height(), targets_[side].top_down()};
  }
  Status render(Studio& studio, const ViewportRequest requests[2]);

 private:
  SceneViews(render::Renderer r, bool top_down, bool bgra)
      : renderer_(std::move(r)), targets_{ViewportTarget(top_down, bgra), ViewportTarget(top_down, bgra)} {}
  render::Renderer renderer_;
  ViewportTarget targets_[2];
  // The track a side draws: the view's own, or a copy with the skinned mesh of the side's glTF
  // file attached (when its skeleton is the clip's: the target's mesh moves the preview too).
  const render::ClipTrack& track_for(Studio& studio, int side, const ClipView& v);
  struct Meshed {
    const render::ClipTrack* key = nullptr;  // the view's track it was made from
    std::string mesh_path;
    bool has_mesh = false;
    render::ClipTrack track;
  };
  Meshed meshed_[2];
  std::map<std::string, std::shared_ptr<const engine::SkinnedMesh>> meshes_;  // by file; null: it has none
  // The layout of the last track per side, so a whole clip stays framed on one stage.
  const render::ClipTrack* laid_out_[2] = {nullptr, nullptr};
  render::Layout layout_[2];
};

}  // namespace p2m::studio

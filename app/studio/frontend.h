// One UI frame of the studio, the same in the window and in --headless: update the model, build
// the ImGui frame, draw the 3D viewports into their textures, then draw ImGui with our renderer.
#pragma once

#include "app/studio/imgui_renderer.h"
#include "app/studio/scene_views.h"
#include "app/studio/studio.h"
#include "app/studio/ui.h"
#include "app/studio/ui_canvas.h"
#include "app/studio/ui_damage.h"

namespace p2m::studio {

class Frontend {
 public:
  // With a current context, GL loaded and the ImGui context created (platform backend first).
  // framebuffer_bgra: framebuffer 0 stores its pixels B, G, R, A (an X11 window on a
  // little-endian machine) rather than R, G, B, A (OSMesa as ours asks for it); the viewports'
  // textures take the same order so copying them there stays a copy. A wrong guess is slower,
  // not wrong.
  static Result<Frontend> create(bool framebuffer_bgra = false);
  // The caller has set io.DisplaySize and io.DeltaTime (a platform backend or the headless loop)
  // and binds the framebuffer to draw into (0 = the window's or OSMesa's).
  Status frame(Studio& studio, int fb_width, int fb_height);
  // The same without Studio::update: for loops that update every turn and draw only some.
  Status draw(Studio& studio, int fb_width, int fb_height);
  bool quit_requested() const { return ui_.quit; }
  const Layout& layout() const { return ui_.layout; }
  // The next draw() rasterises everything again, viewports included (tests compare the two).
  void redraw_all() {
    damage_.invalidate();
    view_key_[0] = view_key_[1] = {};
  }
  // Viewport images copied with a blit (on, the default) or drawn as ImGui quads; the same pixels.
  void copy_viewports(bool on) { copy_viewports_ = on; }
  int copied_viewports() const { return copied_viewports_; }  // in the last draw()
  // Pixels the last draw() rasterised again (the rest came from the canvas), for statistics.
  long long redrawn_pixels() const { return redrawn_pixels_; }

 private:
  Frontend(ImGuiRenderer r, SceneViews v) : renderer_(std::move(r)), views_(std::move(v)) {}
  // What a viewport's picture depends on: the same key draws the same pixels, so it is not redrawn.
  struct ViewKey {
    const void* view = nullptr;
    const void* track = nullptr;
    int frame = -1, width = 0, height = 0;
    render::Camera camera;
    bool frame_camera = false, follow = false;
    bool same(const ViewKey& o) const;
  };
  ImGuiRenderer renderer_;
  SceneViews views_;
  UiCanvas canvas_;
  UiDamage damage_;
  ViewKey view_key_[2];
  std::uint64_t view_version_[2] = {1, 1};
  long long redrawn_pixels_ = 0;
  bool copy_viewports_ = true;
  int copied_viewports_ = 0;
  UiFrame ui_;
  double fps_smoothed_ = 0;
};

}  // namespace p2m::studio

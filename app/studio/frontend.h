// One UI frame of the studio, the same in the window and in --headless: update the model, build
// the ImGui frame, draw the 3D viewports into their textures, then draw ImGui with our renderer.
#pragma once

#include "app/studio/imgui_renderer.h"
#include "app/studio/scene_views.h"
#include "app/studio/studio.h"
#include "app/studio/ui.h"

namespace p2m::studio {

class Frontend {
 public:
  // With a current context, GL loaded and the ImGui context created (platform backend first).
  static Result<Frontend> create();
  // The caller has set io.DisplaySize and io.DeltaTime (a platform backend or the headless loop)
  // and binds the framebuffer to draw into (0 = the window's or OSMesa's).
  Status frame(Studio& studio, int fb_width, int fb_height);
  // The same without Studio::update: for loops that update every turn and draw only some.
  Status draw(Studio& studio, int fb_width, int fb_height);
  bool quit_requested() const { return ui_.quit; }
  const Layout& layout() const { return ui_.layout; }

 private:
  Frontend(ImGuiRenderer r, SceneViews v) : renderer_(std::move(r)), views_(std::move(v)) {}
  ImGuiRenderer renderer_;
  SceneViews views_;
  UiFrame ui_;
  double fps_smoothed_ = 0;
};

}  // namespace p2m::studio

// The frame order matters: ImGui records the viewport textures by name while the panels are
// built, and their content is drawn after ImGui::Render and before the UI is rasterised.
#include "app/studio/frontend.h"

#include <glad/gl.h>
#include <imgui.h>

namespace p2m::studio {

Result<Frontend> Frontend::create() {
  apply_theme();
  auto renderer = ImGuiRenderer::create();
  if (!renderer) return renderer.status();
  auto views = SceneViews::create();
  if (!views) return views.status();
  return Frontend(std::move(*renderer), std::move(*views));
}

Status Frontend::frame(Studio& studio, int fb_width, int fb_height) {
  studio.update(ImGui::GetIO().DeltaTime);
  return draw(studio, fb_width, fb_height);
}

Status Frontend::draw(Studio& studio, int fb_width, int fb_height) {
  const ImGuiIO& io = ImGui::GetIO();
  const double fps = io.DeltaTime > 0 ? 1.0 / io.DeltaTime : 0;
  fps_smoothed_ = fps_smoothed_ == 0 ? fps : fps_smoothed_ * 0.95 + fps * 0.05;
  ui_.quit = false;
  ui_.ui_fps = fps_smoothed_;
  ui_.viewport[0] = ui_.viewport[1] = {};
  for (int side = 0; side < 2; ++side) ui_.viewport_texture[side] = views_.texture(side);
  ImGui::NewFrame();
  draw_ui(studio, ui_);
  ImGui::Render();
  if (Status s = views_.render(studio, ui_.viewport); !s) return s;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(0.08f, 0.085f, 0.095f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  return renderer_.render(ImGui::GetDrawData(), fb_width, fb_height);
}

}  // namespace p2m::studio

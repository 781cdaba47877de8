// The studio's own Dear ImGui renderer on our glad loader (OpenGL 3.3 core): the same code draws
// the UI into the GLFW window and into the OSMesa framebuffer of --headless.
#pragma once

#include <memory>
#include <vector>

#include "app/studio/ui_blit.h"

#include "engine/render/image.h"
#include "engine/status.h"

struct ImDrawData;

namespace p2m::studio {

class ImGuiRenderer {
 public:
  // Needs a current context with GL loaded (render::load_gl) and an ImGui context whose font
  // atlas is final: builds the shader, buffers and the font texture, and registers as backend.
  static Result<ImGuiRenderer> create();
  ImGuiRenderer(ImGuiRenderer&&) noexcept;
  ImGuiRenderer& operator=(ImGuiRenderer&&) noexcept;
  ~ImGuiRenderer();  // with the same context current

  // Draws ImGui::GetDrawData() into the bound framebuffer of size fb_width x fb_height; with
  // `only`, just inside those regions (disjoint; the rest of the framebuffer keeps its pixels).
  // The commands in `blits` (find_blit_images, in command order) are copied, not drawn.
  Status render(const ImDrawData* draw_data, int fb_width, int fb_height, const std::vector<RedrawRegion>* only = nullptr,
                const std::vector<BlitImage>* blits = nullptr);

 private:
  ImGuiRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The bound framebuffer's pixels, top row first (for screenshots of the window).
render::Image read_framebuffer(int width, int height);
// Waits until every GL command so far has executed (frame timing in --headless).
void finish_gl();

}  // namespace p2m::studio

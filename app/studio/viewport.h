// A 3D viewport of the studio: engine/render's Renderer draws a scene into a texture that the UI
// shows with ImGui::Image, so the window and --headless use one drawing path.
#pragma once

#include <memory>

#include "engine/render/camera.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/status.h"

namespace p2m::studio {

class ViewportTarget {
 public:
  // top_down: row 0 of the texture is the picture's top (GL_MESA_framebuffer_flip_y, where the
  // driver has it), as in a window's framebuffer; otherwise GL's bottom-up rows.
  // bgra: the texture stores B, G, R, A. Mesa picks a layout matching the data format only for
  // an unsized internal format, so that case allocates GL_RGBA with GL_BGRA data.
  explicit ViewportTarget(bool top_down = false, bool bgra = false);  // with GL loaded
  ViewportTarget(ViewportTarget&&) noexcept;
  ViewportTarget& operator=(ViewportTarget&&) noexcept;
  ~ViewportTarget();  // with the context current

  // (Re)allocates the texture to width x height, draws, and rebinds the framebuffer bound before.
  Status render(render::Renderer& renderer, const render::Scene& scene, const render::Camera& camera, int width, int height);
  // The GL texture name, stable for the viewport's life; row 0 at the bottom (flip UVs to show it).
  unsigned texture();
  unsigned framebuffer() const;
  bool top_down() const;  // what the texture's rows are (false when asked but the driver cannot)  // the framebuffer the texture is attached to (0 before the first render)
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2m::studio

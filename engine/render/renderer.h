// The OpenGL 3.3 core renderer: draws a Scene seen by a Camera into the framebuffer bound at
// the call (a window's or an offscreen one). It owns GL objects, so create, draw and destroy
// it with the same context current, after render::load_gl.
#pragma once

#include <memory>

#include "engine/render/camera.h"
#include "engine/render/scene.h"
#include "engine/status.h"

namespace p2m::render {

struct RendererOptions {
  int msaa_samples = 4;  // 0 or 1: no multisampling
};

class Renderer {
 public:
  static Result<Renderer> create(const RendererOptions& options = {});
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  // Draws into the viewport (0, 0, width, height) of the currently bound draw framebuffer.
  Status draw(const Scene& scene, const Camera& camera, int width, int height);
  int msaa_samples() const;

 private:
  Renderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2m::render

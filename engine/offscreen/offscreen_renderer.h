// One call from a Scene to pixels without a display: an OffscreenContext with GL loaded and a
// Renderer on it. What `p2m render`, the render tests and the benchmark use.
#pragma once

#include "engine/offscreen/offscreen_context.h"
#include "engine/render/camera.h"
#include "engine/render/image.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"

namespace p2m::offscreen {

class OffscreenRenderer {
 public:
  static Result<OffscreenRenderer> create(int width, int height, const render::RendererOptions& options = {});
  // GL names are per context: the renderer's objects are deleted only with its own context current.
  // With another one current (another renderer's, whose objects have the same names) they are
  // left to die with the context. No GL call is made then: at exit, Mesa may have stopped its
  // threads already, and making a context current would crash.
  ~OffscreenRenderer();
  OffscreenRenderer(OffscreenRenderer&&) noexcept = default;
  OffscreenRenderer& operator=(OffscreenRenderer&& other) noexcept;
  Result<render::Image> render(const render::Scene& scene, const render::Camera& camera);
  Status resize(int width, int height) { return context_.resize(width, height); }
  int width() const { return context_.width(); }
  int height() const { return context_.height(); }
  OffscreenContext& context() { return context_; }
  render::Renderer& renderer() { return renderer_; }

 private:
  OffscreenRenderer(OffscreenContext c, render::Renderer r) : context_(std::move(c)), renderer_(std::move(r)) {}
  // Declared in this order so the renderer's GL objects go before the context does.
  OffscreenContext context_;
  render::Renderer renderer_;
};

}  // namespace p2m::offscreen

// Wiring an OSMesa context to the renderer: create, make current, load GL, draw, read back.
#include "engine/offscreen/offscreen_renderer.h"

namespace p2m::offscreen {

Result<OffscreenRenderer> OffscreenRenderer::create(int width, int height, const render::RendererOptions& options) {
  auto context = OffscreenContext::create(width, height);
  if (!context) return context.status();
  if (Status s = render::load_gl(OffscreenContext::proc_loader()); !s) return s;
  auto renderer = render::Renderer::create(options);
  if (!renderer) return renderer.status();
  return OffscreenRenderer(std::move(*context), std::move(*renderer));
}

OffscreenRenderer::~OffscreenRenderer() {
  if (!context_.is_current()) renderer_.abandon_gl_objects();
}

OffscreenRenderer& OffscreenRenderer::operator=(OffscreenRenderer&& other) noexcept {
  if (this != &other) {
    if (!context_.is_current()) renderer_.abandon_gl_objects();
    renderer_ = std::move(other.renderer_);
    context_ = std::move(other.context_);
  }
  return *this;
}

Result<render::Image> OffscreenRenderer::render(const render::Scene& scene, const render::Camera& camera) {
  if (Status s = context_.make_current(); !s) return s;
  if (Status s = renderer_.draw(scene, camera, context_.width(), context_.height()); !s) return s;
  render::Image image;
  image.width = context_.width();
  image.height = context_.height();
  image.rgba = context_.read_rgba();
  return image;
}

}  // namespace p2m::offscreen

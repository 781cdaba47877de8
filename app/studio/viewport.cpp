// The viewport's framebuffer: a colour texture and a depth renderbuffer, resized on demand.
#include "app/studio/viewport.h"

#include <string>

#include <glad/gl.h>

namespace p2m::studio {

struct ViewportTarget::Impl {
  GLuint fbo = 0, colour = 0, depth = 0;
  int width = 0, height = 0;
  bool top_down = false, bgra = false;
  // The texture keeps its name across resizes: the UI records it before the viewport is drawn.
  void release() {
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (depth) glDeleteRenderbuffers(1, &depth);
    fbo = depth = 0;
    width = height = 0;
  }
  ~Impl() {
    release();
    if (colour) glDeleteTextures(1, &colour);
  }
  GLuint texture() {
    if (!colour) glGenTextures(1, &colour);
    return colour;
  }
  Status ensure(int w, int h) {
    if (fbo && w == width && h == height) return Status::ok();
    release();
    glBindTexture(GL_TEXTURE_2D, texture());
    if (bgra) glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_BGRA, GL_UNSIGNED_BYTE, nullptr);
    else glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    // GL coordinates stay bottom-up; only the storage turns, as a window's framebuffer's does.
    if (top_down) {
      if (glFramebufferParameteri) glFramebufferParameteri(GL_FRAMEBUFFER, GL_FRAMEBUFFER_FLIP_Y_MESA, GL_TRUE);
      else glFramebufferParameteriMESA(GL_FRAMEBUFFER, GL_FRAMEBUFFER_FLIP_Y_MESA, GL_TRUE);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      release();
      return Status::error(format_error("viewport", 0, "framebuffer incomplete", "GL_FRAMEBUFFER_COMPLETE",
                                        std::to_string(w) + "x" + std::to_string(h)));
    }
    width = w;
    height = h;
    return Status::ok();
  }
};

ViewportTarget::ViewportTarget(bool top_down, bool bgra) : impl_(std::make_unique<Impl>()) {
  impl_->bgra = bgra;
  impl_->top_down = top_down && GLAD_GL_MESA_framebuffer_flip_y && (glFramebufferParameteri || glFramebufferParameteriMESA);
}
ViewportTarget::ViewportTarget(ViewportTarget&&) noexcept = default;
ViewportTarget& ViewportTarget::operator=(ViewportTarget&&) noexcept = default;
ViewportTarget::~ViewportTarget() = default;

Status ViewportTarget::render(render::Renderer& renderer, const render::Scene& scene, const render::Camera& camera,
                              int width, int height) {
  if (width < 1 || height < 1) return Status::ok();  // a collapsed panel draws nothing
  GLint previous = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
  Status s = impl_->ensure(width, height);
  if (s) {
    glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
    s = renderer.draw(scene, camera, width, height);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
  return s;
}

unsigned ViewportTarget::texture() { return impl_->texture(); }
unsigned ViewportTarget::framebuffer() const { return impl_->fbo; }
bool ViewportTarget::top_down() const { return impl_->top_down; }
int ViewportTarget::width() const { return impl_->width; }
int ViewportTarget::height() const { return impl_->height; }

}  // namespace p2m::studio

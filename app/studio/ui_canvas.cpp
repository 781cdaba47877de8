// UiCanvas: one RGBA8 texture behind a framebuffer object; present is a same-size blit.
#include "app/studio/ui_canvas.h"

#include <glad/gl.h>

#include <string>

namespace p2m::studio {

struct UiCanvas::Impl {
  bool direct = false;
  GLuint fbo = 0, colour = 0;
  int width = 0, height = 0;
  ~Impl() {
    if (colour) glDeleteTextures(1, &colour);
    if (fbo) glDeleteFramebuffers(1, &fbo);
  }
};

UiCanvas::UiCanvas(bool direct) : impl_(std::make_unique<Impl>()) { impl_->direct = direct; }
bool UiCanvas::direct() const { return impl_->direct; }
UiCanvas::UiCanvas(UiCanvas&&) noexcept = default;
UiCanvas& UiCanvas::operator=(UiCanvas&&) noexcept = default;
UiCanvas::~UiCanvas() = default;

Status UiCanvas::bind(int width, int height, bool* resized) {
  Impl& m = *impl_;
  *resized = false;
  if (m.direct) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    *resized = m.width != width || m.height != height;
    m.width = width;
    m.height = height;
    glViewport(0, 0, width, height);
    return Status::ok();
  }
  if (!m.fbo) glGenFramebuffers(1, &m.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  if (m.width != width || m.height != height || !m.colour) {
    if (!m.colour) glGenTextures(1, &m.colour);
    glBindTexture(GL_TEXTURE_2D, m.colour);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glBindTexture(GL_TEXTURE_2D, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m.colour, 0);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      return Status::error(format_error("ui canvas", 0, "incomplete framebuffer", "GL_FRAMEBUFFER_COMPLETE", std::to_string(status)));
    m.width = width;
    m.height = height;
    *resized = true;
  }
  glViewport(0, 0, width, height);
  return Status::ok();
}

void UiCanvas::present() {
  const Impl& m = *impl_;
  if (m.direct) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, m.width, m.height, 0, 0, m.width, m.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace p2m::studio

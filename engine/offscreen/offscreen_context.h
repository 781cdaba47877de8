// An offscreen OpenGL 3.3 core context (OSMesa, llvmpipe) drawing into a buffer we own.
// The only file of the project that sees GL/osmesa.h; reusable by the renderer and the studio.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/render/gl_loader.h"
#include "engine/status.h"

namespace p2m::offscreen {

class OffscreenContext {
 public:
  // Creates the context and makes it current (the framebuffer is width x height RGBA8 with a
  // 24-bit depth buffer). Call render::load_gl(OffscreenContext::proc_loader()) afterwards.
  static Result<OffscreenContext> create(int width, int height);

  OffscreenContext(OffscreenContext&&) noexcept;
  OffscreenContext& operator=(OffscreenContext&&) noexcept;
  ~OffscreenContext();

  Status make_current();
  bool is_current() const;  // this context is the calling thread's current one
  // Reallocates the framebuffer; the context stays current.
  Status resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  // Finishes drawing and returns the framebuffer, top row first, width * height * 4 bytes.
  std::vector<std::uint8_t> read_rgba() const;

  static render::GlProcLoader proc_loader();

 private:
  OffscreenContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace p2m::offscreen

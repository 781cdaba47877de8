// OSMesa behind the OffscreenContext interface: a 3.3 core profile context rendering into a
// user buffer (bottom row first, as GL writes it), read back flipped.
#include "engine/offscreen/offscreen_context.h"

#include <GL/osmesa.h>  // constants only: the functions come through osmesa_api()

#include <cstring>
#include <string>

#include "engine/offscreen/osmesa_library.h"

namespace p2m::offscreen {

namespace {
constexpr int kMaxSide = 16384;

// Only reached once a context exists, so the library is loaded.
render::GlProc lookup(const char* name) { return (*osmesa_api())->get_proc_address(name); }
}  // namespace

struct OffscreenContext::Impl {
  const OsmesaApi* api = nullptr;
  OsmesaApi::Context context = nullptr;
  std::vector<std::uint8_t> buffer;
  ~Impl() {
    if (context) api->destroy_context(context);
  }
};

static Status check_size(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    return Status::error(format_error("offscreen", 0, "bad framebuffer size",
                                      "1.." + std::to_string(kMaxSide) + " pixels a side",
                                      std::to_string(width) + "x" + std::to_string(height)));
  return Status::ok();
}

Result<OffscreenContext> OffscreenContext::create(int width, int height) {
  if (Status s = check_size(width, height); !s) return s;
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  auto api = osmesa_api();
  if (!api) return api.status();
  OffscreenContext c;
  c.impl_ = std::make_unique<Impl>();
  c.impl_->api = *api;
  c.impl_->context = c.impl_->api->create_context_attribs(attribs, nullptr);
  if (!c.impl_->context)
    return Status::error(format_error("offscreen", 0, "cannot create an OSMesa context", "OpenGL 3.3 core (llvmpipe)",
                                      "OSMesaCreateContextAttribs failed"));
  if (Status s = c.resize(width, height); !s) return s;
  return c;
}

OffscreenContext::OffscreenContext(OffscreenContext&&) noexcept = default;
OffscreenContext& OffscreenContext::operator=(OffscreenContext&&) noexcept = default;
OffscreenContext::~OffscreenContext() = default;

Status OffscreenContext::make_current() {
  if (!impl_ || !impl_->context)
    return Status::error(format_error("offscreen", 0, "no context", "a created context", "a moved-from one"));
  if (!impl_->api->make_current(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
    return Status::error(format_error("offscreen", 0, "cannot make the OSMesa context current", "success",
                                      std::to_string(width_) + "x" + std::to_string(height_) + " buffer rejected"));
  return Status::ok();
}

bool OffscreenContext::is_current() const {
  return impl_ && impl_->context && impl_->api->get_current_context() == impl_->context;
}

Status OffscreenContext::resize(int width, int height) {
  if (Status s = check_size(width, height); !s) return s;
  impl_->buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  width_ = width;
  height_ = height;
  return make_current();
}

std::vector<std::uint8_t> OffscreenContext::read_rgba() const {
  // glFinish through the loader: this file must not link against libGL symbols directly.
  using FinishFn = void (*)();
  static const auto finish = reinterpret_cast<FinishFn>(impl_->api->get_proc_address("glFinish"));
  if (finish) finish();
  std::vector<std::uint8_t> out(impl_->buffer.size());
  const size_t row = static_cast<size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(&out[static_cast<size_t>(y) * row], &impl_->buffer[static_cast<size_t>(height_ - 1 - y) * row], row);
  return out;
}

render::GlProcLoader OffscreenContext::proc_loader() { return &lookup; }

}  // namespace p2m::offscreen

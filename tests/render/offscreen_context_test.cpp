// The OSMesa context on its own: a 3.3 core context, a clear colour read back top row first,
// and a refused size.
#include <doctest/doctest.h>

#include <glad/gl.h>

#include "engine/offscreen/offscreen_context.h"

using namespace p2m;

TEST_CASE("an offscreen context is OpenGL 3.3 core and reads back what was drawn, top row first") {
  auto ctx = offscreen::OffscreenContext::create(8, 4);
  REQUIRE_MESSAGE(ctx, ctx.message());
  REQUIRE_MESSAGE(render::load_gl(offscreen::OffscreenContext::proc_loader()), "load_gl");
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  CHECK(major * 10 + minor >= 33);
  CHECK((profile & GL_CONTEXT_CORE_PROFILE_BIT) != 0);
  // Green everywhere, then red in the bottom row only (GL's y = 0).
  glClearColor(0, 1, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, 8, 1);
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const std::vector<std::uint8_t> px = ctx->read_rgba();
  REQUIRE(px.size() == 8u * 4u * 4u);
  CHECK(px[0] == 0);    // top-left is green
  CHECK(px[1] == 255);
  const size_t bottom = 3u * 8u * 4u;  // first pixel of the last row
  CHECK(px[bottom] == 255);
  CHECK(px[bottom + 1] == 0);
}

TEST_CASE("an offscreen context refuses a zero or huge size with a message") {
  auto zero = offscreen::OffscreenContext::create(0, 10);
  REQUIRE_FALSE(zero);
  CHECK(zero.message().find("bad framebuffer size") != std::string::npos);
  CHECK(zero.message().find("0x10") != std::string::npos);
  auto huge = offscreen::OffscreenContext::create(100000, 10);
  CHECK_FALSE(huge);
}

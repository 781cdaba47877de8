// The whole UI drawn headless in this process through the same Frontend as the window: the
// picture must show both viewports (blue source, orange target) and every panel's title bar
// where the fixed layout put it.
#include <doctest/doctest.h>

#include <imgui.h>

#include <algorithm>

#include "app/studio/frontend.h"
#include "engine/offscreen/offscreen_context.h"
#include "engine/render/gl_loader.h"
#include "tests/render/render_check.h"
#include "tests/test_paths.h"

using namespace p2m;
using namespace p2m::studio;

namespace {

struct Shot {
  render::Image image;
  Layout layout;
};

// Draws `frames` UI frames of a studio holding `files` into a w x h OSMesa framebuffer.
Shot draw_studio(const std::vector<std::string>& files, int w, int h, int frames) {
  auto context = offscreen::OffscreenContext::create(w, h);
  REQUIRE(context);
  REQUIRE(render::load_gl(offscreen::OffscreenContext::proc_loader()));
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::GetIO().DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
  Shot shot;
  {
    Studio studio{Settings{}};
    if (!files.empty()) REQUIRE(studio.open_source(files[0]));
    if (files.size() > 1) REQUIRE(studio.open_target(files[1]));
    auto frontend = Frontend::create();
    REQUIRE(frontend);
    for (int i = 0; i < frames; ++i) {
      ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
      REQUIRE(frontend->frame(studio, w, h));
    }
    shot.image = {w, h, context->read_rgba()};
    shot.layout = frontend->layout();
  }
  ImGui::DestroyContext();
  return shot;
}

// Bytes of the current framebuffer that differ from `expected`; a differing picture is kept.
size_t differing_bytes(const offscreen::OffscreenContext& context, const std::vector<std::uint8_t>& expected, int w, int h,
                       const char* name) {
  const std::vector<std::uint8_t> got = context.read_rgba();
  REQUIRE(got.size() == expected.size());
  size_t differing = 0;
  for (size_t i = 0; i < got.size(); ++i) differing += got[i] != expected[i];
  if (differing) MESSAGE("kept: " << test::keep_artifact({w, h, got}, name));
  return differing;
}

int count_in(const render::Image& im, const Rect& r, glm::vec4 colour) {
  int n = 0;
  for (int y = static_cast<int>(r.y); y < static_cast<int>(r.y + r.h); ++y)
    for (int x = static_cast<int>(r.x); x < static_cast<int>(r.x + r.w); ++x) n += test::is_shade_of(im.pixel(x, y), colour);
  return n;
}

}  // namespace

TEST_CASE("headless UI: the source viewport shows the blue skeleton, the target viewport the orange one") {
  const Shot s = draw_studio({test::shared_data("dog/D1_010_KAN01_002.bvh"), test::source_path("samples/trex_poses.bvh")}, 1280, 800, 3);
  const Rect& v = s.layout.viewports;
  // The images sit below a line of text; split the panel in halves.
  const Rect left{v.x + 4, v.y + 40, v.w / 2 - 8, v.h - 48}, right{v.x + v.w / 2 + 4, v.y + 40, v.w / 2 - 8, v.h - 48};
  const glm::vec4 blue = render::track_colour(0), orange = render::track_colour(1);
  const int left_blue = count_in(s.image, left, blue), right_orange = count_in(s.image, right, orange);
  if (left_blue < 200 || right_orange < 200) MESSAGE("kept: " << test::keep_artifact(s.image, "studio_headless_viewports"));
  CHECK(left_blue >= 200);
  CHECK(right_orange >= 200);
  CHECK(count_in(s.image, right, blue) < left_blue / 10);  // each skeleton in its own viewport
  CHECK(count_in(s.image, left, orange) < right_orange / 10);
}

TEST_CASE("headless UI: every panel has its title bar at its layout position") {
  const Shot s = draw_studio({test::shared_data("dog/D1_010_KAN01_002.bvh")}, 1280, 800, 2);
  const ImVec4 title = ImVec4(0.09f, 0.095f, 0.105f, 1);  // theme.cpp's TitleBg
  const Rect panels[] = {s.layout.files, s.layout.pairing, s.layout.log, s.layout.viewports, s.layout.inspector,
                         s.layout.timeline, s.layout.training};
  for (const Rect& r : panels) {
    // The bar's right end is plain title colour; its left end carries the title's bright text.
    const std::uint8_t* bar = s.image.pixel(static_cast<int>(r.x + r.w - 8), static_cast<int>(r.y + 6));
    CHECK(test::near_colour(bar, glm::vec4(title.x, title.y, title.z, 1), 3));
    int bright = 0;
    for (int x = static_cast<int>(r.x + 4); x < static_cast<int>(r.x + 60); ++x)
      for (int y = static_cast<int>(r.y + 2); y < static_cast<int>(r.y + 16); ++y) bright += s.image.pixel(x, y)[0] > 150;
    CHECK(bright > 10);
  }
}

TEST_CASE("headless UI: with no files every panel still draws and the viewports are empty") {
  const Shot s = draw_studio({}, 1024, 700, 2);
  CHECK(s.layout.viewports.w > 100);
  const Rect& v = s.layout.viewports;
  const Rect images{v.x + 4, v.y + 40, v.w - 8, v.h - 48};  // below the SOURCE / TARGET labels
  CHECK(count_in(s.image, images, render::track_colour(0)) == 0);
  CHECK(count_in(s.image, images, render::track_colour(1)) == 0);
}

TEST_CASE("headless UI: frames redraw only what changed, and the picture equals a full redraw, viewports copied or drawn") {
  const int w = 1280, h = 800;
  auto context = offscreen::OffscreenContext::create(w, h);
  REQUIRE(context);
  REQUIRE(render::load_gl(offscreen::OffscreenContext::proc_loader()));
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::GetIO().DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
  {
    Studio studio{Settings{}};
    REQUIRE(studio.open_source(test::shared_data("dog/D1_010_KAN01_002.bvh")));
    REQUIRE(studio.open_target(test::source_path("samples/trex_poses.bvh")));
    auto frontend = Frontend::create();
    REQUIRE(frontend);
    const long long whole = static_cast<long long>(w) * h;
    long long smallest = whole;
    // Playing: the viewports, the timeline and the inspector move; the other panels do not.
    for (int i = 0; i < 12; ++i) {
      ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
      REQUIRE(frontend->frame(studio, w, h));
      if (i > 2) smallest = std::min(smallest, frontend->redrawn_pixels());
    }
    CHECK(smallest < whole / 2);  // the two viewports, a cursor and a few numbers
    const std::vector<std::uint8_t> partial = context->read_rgba();
    // The same state drawn from scratch: every pixel must match the incrementally drawn one.
    frontend->redraw_all();
    REQUIRE(frontend->draw(studio, w, h));
    CHECK(frontend->redrawn_pixels() == whole);
    const std::vector<std::uint8_t> full = context->read_rgba();
    REQUIRE(full.size() == partial.size());
    size_t differing = 0;
    for (size_t i = 0; i < full.size(); ++i) differing += full[i] != partial[i];
    if (differing) MESSAGE("kept: " << test::keep_artifact({w, h, partial}, "studio_partial_redraw"));
    CHECK(differing == 0);
    // The viewports copied with a blit are the pixels ImGui's textured quads draw.
    CHECK(frontend->copied_viewports() == 2);
    frontend->copy_viewports(false);
    frontend->redraw_all();
    REQUIRE(frontend->draw(studio, w, h));
    CHECK(frontend->copied_viewports() == 0);
    CHECK(differing_bytes(*context, full, w, h, "studio_viewports_drawn") == 0);
    frontend->copy_viewports(true);
    // Paused and untouched: nothing is rasterised at all.
    studio.playback.pause();
    REQUIRE(frontend->draw(studio, w, h));
    REQUIRE(frontend->draw(studio, w, h));
    CHECK(frontend->redrawn_pixels() == 0);
    // Viewport textures in B, G, R, A order (the window's): the same picture.
    {
      auto bgra = Frontend::create(/*framebuffer_bgra=*/true);
      REQUIRE(bgra);
      studio.playback.play();  // the same frame as `full`: playback was paused after it
      REQUIRE(bgra->draw(studio, w, h));
      CHECK(bgra->copied_viewports() == 2);
      CHECK(differing_bytes(*context, full, w, h, "studio_viewports_bgra") == 0);
    }
  }
  ImGui::DestroyContext();
}

// Which pixels the studio redraws: rectangle sets (pixel_rects), the triangles of ImGui draw lists
// that changed (UiDamage) and the viewport images copied instead of drawn (ui_blit), on draw
// lists built by hand and checked against hand-computed rectangles.
#include <doctest/doctest.h>

#include <imgui.h>

#include "app/studio/pixel_rects.h"
#include "app/studio/ui_blit.h"
#include "app/studio/ui_damage.h"

using namespace p2m::studio;

namespace {

long long total_area(const std::vector<PixelRect>& rects) {
  long long a = 0;
  for (const PixelRect& r : rects) a += r.area();
  return a;
}

bool overlap(const std::vector<PixelRect>& rects) {
  for (size_t i = 0; i < rects.size(); ++i)
    for (size_t j = i + 1; j < rects.size(); ++j)
      if (!intersect(rects[i], rects[j]).empty()) return true;
  return false;
}

// A draw list of axis-aligned quads, one command per texture run, like ImGui's.
struct Quads {
  ImDrawList list{nullptr};
  ImDrawData data;
  ImDrawList* lists[1] = {&list};
  Quads() {
    data.Valid = true;
    data.CmdLists = lists;
    data.CmdListsCount = 1;
    data.DisplayPos = ImVec2(0, 0);
    data.DisplaySize = ImVec2(200, 100);
    data.FramebufferScale = ImVec2(1, 1);
  }
  void quad(float x0, float y0, float x1, float y1, std::uintptr_t texture, ImU32 colour = IM_COL32_WHITE) {
    const auto base = static_cast<ImDrawIdx>(list.VtxBuffer.Size);
    list.VtxBuffer.push_back({ImVec2(x0, y0), ImVec2(0, 1), colour});
    list.VtxBuffer.push_back({ImVec2(x1, y0), ImVec2(1, 1), colour});
    list.VtxBuffer.push_back({ImVec2(x1, y1), ImVec2(1, 0), colour});
    list.VtxBuffer.push_back({ImVec2(x0, y1), ImVec2(0, 0), colour});
    for (ImDrawIdx i : {0, 1, 2, 0, 2, 3}) list.IdxBuffer.push_back(static_cast<ImDrawIdx>(base + i));
    ImDrawCmd cmd;
    cmd.ClipRect = ImVec4(0, 0, 200, 100);
    cmd.TextureId = reinterpret_cast<ImTextureID>(texture);
    cmd.IdxOffset = static_cast<unsigned>(list.IdxBuffer.Size - 6);
    cmd.ElemCount = 6;
    list.CmdBuffer.push_back(cmd);
  }
  void move(int quad, float dx) {
    for (int v = 4 * quad; v < 4 * quad + 4; ++v) list.VtxBuffer[v].pos.x += dx;
  }
};

}  // namespace

TEST_CASE("damage rectangles merge when they touch and waste little, and stay apart otherwise") {
  // Side by side: one rectangle, no waste.
  auto m = merge_rects({{0, 0, 10, 10}, {10, 0, 20, 10}}, 6);
  REQUIRE(m.size() == 1);
  CHECK(m[0].x0 == 0);
  CHECK(m[0].x1 == 20);
  // Touching at a corner: their box would be twice their area, so they stay two.
  m = merge_rects({{0, 0, 10, 10}, {10, 10, 20, 20}}, 6);
  CHECK(m.size() == 2);
  // Far apart, more than the cap: the two nearest become their box, the far one stays.
  m = merge_rects({{0, 0, 1, 1}, {7, 7, 8, 8}, {9, 9, 10, 10}}, 2);
  REQUIRE(m.size() == 2);
  CHECK(m[0] == PixelRect{0, 0, 1, 1});
  CHECK(m[1] == PixelRect{7, 7, 10, 10});
  m = merge_rects({{0, 0, 1, 1}, {5, 5, 6, 6}, {9, 9, 10, 10}}, 1);
  REQUIRE(m.size() == 1);
  CHECK(m[0].area() == 100);
  // Empty ones vanish.
  CHECK(merge_rects({{3, 3, 3, 9}}, 6).empty());
}

TEST_CASE("subtracting and making disjoint keep exactly the pixels, without overlap") {
  const PixelRect a{0, 0, 10, 10}, hole{3, 4, 6, 7};
  const std::vector<PixelRect> ring = subtract(a, hole);
  CHECK(ring.size() == 4);
  CHECK(total_area(ring) == 100 - 9);
  CHECK_FALSE(overlap(ring));
  for (const PixelRect& r : ring) CHECK(intersect(r, hole).empty());
  CHECK(subtract(a, {20, 20, 30, 30}) == std::vector<PixelRect>{a});
  CHECK(subtract(a, {-5, -5, 15, 15}).empty());
  // Two overlapping by a 5x5 square: 100 + 100 - 25 pixels, once each.
  const std::vector<PixelRect> d = make_disjoint({{0, 0, 10, 10}, {5, 5, 15, 15}});
  CHECK(total_area(d) == 175);
  CHECK_FALSE(overlap(d));
}

TEST_CASE("a moved quad is redrawn where it was and where it is, not over its whole list") {
  Quads q;
  q.quad(0, 0, 200, 100, 1);   // a window background
  q.quad(10, 10, 20, 20, 1);   // a cursor
  UiDamage damage;
  CHECK(damage.update(&q.data, 200, 100, nullptr).size() == 1);  // the first frame: everything
  CHECK(damage.update(&q.data, 200, 100, nullptr).empty());       // nothing changed
  q.move(1, 50);
  const std::vector<PixelRect> dirty = damage.update(&q.data, 200, 100, nullptr);
  CHECK_FALSE(overlap(dirty));
  // Exactly the two 10x10 places (GL covers pixels whose centres are inside: no padding).
  CHECK(total_area(dirty) == 2 * 100);
  long long old_place = 0, new_place = 0;
  for (const PixelRect& r : dirty) {
    old_place += intersect(r, {10, 10, 20, 20}).area();
    new_place += intersect(r, {60, 10, 70, 20}).area();
  }
  CHECK(old_place == 100);
  CHECK(new_place == 100);
}

TEST_CASE("a list whose indices change, or that samples a redrawn texture, is redrawn where it matters") {
  Quads q;
  q.quad(0, 0, 100, 100, 1);
  q.quad(120, 10, 180, 60, 7);  // a viewport image
  std::uint64_t version = 1;
  const auto versions = [&](std::uintptr_t tex) -> std::uint64_t { return tex == 7 ? version : 0; };
  UiDamage damage;
  damage.update(&q.data, 200, 100, versions);
  ++version;  // the viewport drew again: only its quad's pixels
  std::vector<PixelRect> dirty = damage.update(&q.data, 200, 100, versions);
  CHECK(total_area(dirty) == 60 * 50);
  // Another layout (a quad more): the list's rectangle, before and after.
  q.quad(0, 0, 5, 5, 1);
  dirty = damage.update(&q.data, 200, 100, versions);
  CHECK(total_area(dirty) >= 180 * 100);
}

TEST_CASE("an untinted quad of its texture's size on whole pixels is copied; the pixels under it start at its command") {
  Quads q;
  q.quad(0, 0, 200, 100, 1);
  q.quad(20, 10, 120, 90, 7);                    // 100 x 80: copied
  q.quad(130, 10, 150, 30, 7, IM_COL32(255, 0, 0, 255));  // tinted: drawn
  q.quad(150.5f, 10, 170.5f, 30, 8);             // between pixels: drawn
  q.quad(170, 10, 190, 40, 8);                   // not the texture's size: drawn
  const auto source = [](std::uintptr_t tex) -> BlitSource {
    if (tex == 7) return {5, 100, 80};
    if (tex == 8) return {6, 20, 20};
    return {};
  };
  const std::vector<BlitImage> blits = find_blit_images(&q.data, 200, 100, source);
  REQUIRE(blits.size() == 1);
  CHECK(blits[0].command == 1);
  CHECK(blits[0].screen == PixelRect{20, 10, 120, 90});
  CHECK(blits[0].source.framebuffer == 5);
  const std::vector<RedrawRegion> regions = redraw_regions({{0, 0, 200, 100}}, blits);
  long long under = 0, rest = 0;
  std::vector<PixelRect> rects;
  for (const RedrawRegion& r : regions) {
    (r.first_command == 1 ? under : rest) += r.rect.area();
    CHECK((r.first_command == 0 || r.first_command == 1));
    rects.push_back(r.rect);
  }
  CHECK(under == 100 * 80);
  CHECK(rest == 200 * 100 - 100 * 80);
  CHECK_FALSE(overlap(rects));
}

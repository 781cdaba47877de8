// UiDamage: a 64-bit hash per draw list (its bytes, its commands, the versions of the textures
// it samples, its index in the draw order) and the union of its clip rectangles.
#include "app/studio/ui_damage.h"

#include <imgui.h>

#include <algorithm>
#include <cstring>

namespace p2m::studio {

namespace {

struct Hasher {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  void mix(std::uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdULL;
  }
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t v;
      std::memcpy(&v, p + i, 8);
      mix(v);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + i, n - i);
    mix(tail ^ n);
  }
};

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

bool touch(const PixelRect& a, const PixelRect& b) { return a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1; }

}  // namespace

std::vector<PixelRect> merge_rects(std::vector<PixelRect> rects, int max_rects) {
  std::erase_if(rects, [](const PixelRect& r) { return r.empty(); });
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < rects.size() && !merged; ++i)
      for (size_t j = i + 1; j < rects.size() && !merged; ++j)
        if (touch(rects[i], rects[j]) && unite(rects[i], rects[j]).area() <= (rects[i].area() + rects[j].area()) * 11 / 10) {
          rects[i] = unite(rects[i], rects[j]);
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
  }
  if (static_cast<int>(rects.size()) > max_rects) {
    PixelRect all;
    for (const PixelRect& r : rects) all = unite(all, r);
    rects = {all};
  }
  return rects;
}

std::vector<PixelRect> UiDamage::update(const ImDrawData* data, int fb_width, int fb_height, const TextureVersion& version) {
  const PixelRect screen{0, 0, fb_width, fb_height};
  std::vector<PixelRect> dirty;
  if (fb_width != width_ || fb_height != height_) full_ = true;
  width_ = fb_width;
  height_ = fb_height;
  for (auto& [list, state] : last_) state.seen = false;
  if (data) {
    const ImVec2 off = data->DisplayPos, scale = data->FramebufferScale;
    for (int n = 0; n < data->CmdListsCount; ++n) {
      const ImDrawList* list = data->CmdLists[n];
      Hasher h;
      h.mix(static_cast<std::uint64_t>(n));
      h.bytes(list->VtxBuffer.Data, static_cast<size_t>(list->VtxBuffer.Size) * sizeof(ImDrawVert));
      h.bytes(list->IdxBuffer.Data, static_cast<size_t>(list->IdxBuffer.Size) * sizeof(ImDrawIdx));
      PixelRect rect;
      for (const ImDrawCmd& cmd : list->CmdBuffer) {
        const auto tex = reinterpret_cast<std::uintptr_t>(cmd.GetTexID());
        h.bytes(&cmd.ClipRect, sizeof cmd.ClipRect);
        h.mix(tex);
        h.mix(version ? version(tex) : 0);
        h.mix((static_cast<std::uint64_t>(cmd.ElemCount) << 32) ^ cmd.IdxOffset ^ (static_cast<std::uint64_t>(cmd.VtxOffset) << 20));
        h.mix(reinterpret_cast<std::uintptr_t>(cmd.UserCallback));
        // Clip rectangles are in display coordinates; widen by a pixel for rounding.
        PixelRect r{static_cast<int>((cmd.ClipRect.x - off.x) * scale.x) - 1, static_cast<int>((cmd.ClipRect.y - off.y) * scale.y) - 1,
                    static_cast<int>((cmd.ClipRect.z - off.x) * scale.x) + 2, static_cast<int>((cmd.ClipRect.w - off.y) * scale.y) + 2};
        rect = unite(rect, r);
      }
      // A window's first commands clip to the whole display: its vertices bound it tighter.
      float vx0 = 1e30f, vy0 = 1e30f, vx1 = -1e30f, vy1 = -1e30f;
      for (const ImDrawVert& v : list->VtxBuffer) {
        vx0 = std::min(vx0, v.pos.x), vy0 = std::min(vy0, v.pos.y);
        vx1 = std::max(vx1, v.pos.x), vy1 = std::max(vy1, v.pos.y);
      }
      if (list->VtxBuffer.Size > 0)
        rect = {std::max(rect.x0, static_cast<int>((vx0 - off.x) * scale.x) - 1), std::max(rect.y0, static_cast<int>((vy0 - off.y) * scale.y) - 1),
                std::min(rect.x1, static_cast<int>((vx1 - off.x) * scale.x) + 2), std::min(rect.y1, static_cast<int>((vy1 - off.y) * scale.y) + 2)};
      rect = {std::max(rect.x0, 0), std::max(rect.y0, 0), std::min(rect.x1, fb_width), std::min(rect.y1, fb_height)};
      auto [it, fresh] = last_.try_emplace(list);
      ListState& s = it->second;
      if (fresh || s.hash != h.h) {
        dirty.push_back(s.rect);  // where it was (empty when new) ...
        dirty.push_back(rect);    // ... and where it is
      }
      s = {h.h, rect, true};
    }
  }
  // Lists gone since last frame (a closed popup, a tooltip): their pixels must be redrawn.
  for (auto it = last_.begin(); it != last_.end();) {
    if (!it->second.seen) {
      dirty.push_back(it->second.rect);
      it = last_.erase(it);
    } else {
      ++it;
    }
  }
  if (full_) {
    full_ = false;
    return {screen};
  }
  return merge_rects(std::move(dirty), kMaxRects);
}

}  // namespace p2m::studio

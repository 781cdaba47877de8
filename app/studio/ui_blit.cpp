#include "app/studio/ui_blit.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace p2m::studio {

namespace {

bool whole(float v, int* out) {
  const float r = std::round(v);
  if (std::fabs(v - r) > 1e-3f) return false;
  *out = static_cast<int>(r);
  return true;
}

// The quad's pixel rectangle, when the command is one upright, untinted image quad of size w x h.
bool image_quad(const ImDrawList& list, const ImDrawCmd& cmd, const ImDrawData& data, const BlitSource& source, PixelRect* out) {
  const int w = source.width, h = source.height;
  const float top_v = source.top_down ? 0.0f : 1.0f;
  if (cmd.ElemCount != 6 || cmd.UserCallback) return false;
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (unsigned e = 0; e < 6; ++e) {
    const size_t i = static_cast<size_t>(list.IdxBuffer[static_cast<int>(cmd.IdxOffset + e)]) + cmd.VtxOffset;
    if (i >= static_cast<size_t>(list.VtxBuffer.Size)) return false;
    const ImDrawVert& v = list.VtxBuffer[static_cast<int>(i)];
    if (v.col != IM_COL32_WHITE) return false;
    x0 = std::min(x0, v.pos.x), y0 = std::min(y0, v.pos.y), x1 = std::max(x1, v.pos.x), y1 = std::max(y1, v.pos.y);
  }
  // Every corner carries its own UV: u 0 on the left, v top_v at the top.
  for (unsigned e = 0; e < 6; ++e) {
    const ImDrawVert& v = list.VtxBuffer[static_cast<int>(list.IdxBuffer[static_cast<int>(cmd.IdxOffset + e)] + cmd.VtxOffset)];
    const bool left = v.pos.x == x0, top = v.pos.y == y0;
    if ((!left && v.pos.x != x1) || (!top && v.pos.y != y1)) return false;
    if (v.uv.x != (left ? 0.0f : 1.0f) || v.uv.y != (top ? top_v : 1.0f - top_v)) return false;
  }
  PixelRect r;
  const ImVec2 off = data.DisplayPos, scale = data.FramebufferScale;
  if (!whole((x0 - off.x) * scale.x, &r.x0) || !whole((y0 - off.y) * scale.y, &r.y0) || !whole((x1 - off.x) * scale.x, &r.x1) ||
      !whole((y1 - off.y) * scale.y, &r.y1))
    return false;
  if (r.x1 - r.x0 != w || r.y1 - r.y0 != h) return false;
  *out = r;
  return true;
}

}  // namespace

PixelRect command_scissor(const ImDrawCmd& cmd, const ImDrawData& data) {
  const ImVec2 off = data.DisplayPos, scale = data.FramebufferScale;
  return {static_cast<int>((cmd.ClipRect.x - off.x) * scale.x), static_cast<int>((cmd.ClipRect.y - off.y) * scale.y),
          static_cast<int>((cmd.ClipRect.z - off.x) * scale.x), static_cast<int>((cmd.ClipRect.w - off.y) * scale.y)};
}

std::vector<BlitImage> find_blit_images(const ImDrawData* data, int fb_width, int fb_height, const BlitSourceOf& source_of) {
  std::vector<BlitImage> out;
  if (!data || !source_of) return out;
  int index = 0;
  for (int n = 0; n < data->CmdListsCount; ++n) {
    const ImDrawList* list = data->CmdLists[n];
    for (int c = 0; c < list->CmdBuffer.Size; ++c, ++index) {
      const ImDrawCmd& cmd = list->CmdBuffer[c];
      const BlitSource source = source_of(reinterpret_cast<std::uintptr_t>(cmd.GetTexID()));
      if (!source.framebuffer) continue;
      PixelRect image;
      if (!image_quad(*list, cmd, *data, source, &image)) continue;
      const PixelRect screen = intersect(intersect(image, command_scissor(cmd, *data)), {0, 0, fb_width, fb_height});
      if (screen.empty()) continue;
      out.push_back({index, screen, image, source});
    }
  }
  return out;
}

std::vector<RedrawRegion> redraw_regions(const std::vector<PixelRect>& dirty, const std::vector<BlitImage>& images) {
  std::vector<RedrawRegion> out;
  for (const PixelRect& d : dirty) {
    std::vector<PixelRect> rest = {d};
    // The last image drawn over a pixel decides what is hidden there: cut from the last one back.
    for (auto it = images.rbegin(); it != images.rend(); ++it) {
      std::vector<PixelRect> next;
      for (const PixelRect& r : rest) {
        if (const PixelRect inside = intersect(r, it->screen); !inside.empty()) out.push_back({inside, it->command});
        for (const PixelRect& q : subtract(r, it->screen)) next.push_back(q);
      }
      rest = std::move(next);
    }
    for (const PixelRect& r : rest) out.push_back({r, 0});
  }
  return out;
}

}  // namespace p2m::studio

// UiDamage: a 64-bit hash per draw list (its bytes, its commands, the versions of the textures
// it samples, its index in the draw order) says whether it changed; last frame's vertices and
// indices say which triangles did.
#include "app/studio/ui_damage.h"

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

// More rectangles than this from one list: its whole rectangle is cheaper to clip against.
constexpr size_t kMaxRectsPerList = 24;
// Changed triangles closer than this many pixels share a rectangle (a line of digits).
constexpr int kJoinGap = 4;

struct Frame {  // display coordinates to framebuffer pixels, clamped to the framebuffer
  ImVec2 off, scale;
  int width, height;
  PixelRect box(float x0, float y0, float x1, float y1, int pad) const {
    const PixelRect r = covering((x0 - off.x) * scale.x, (y0 - off.y) * scale.y, (x1 - off.x) * scale.x, (y1 - off.y) * scale.y);
    return intersect({r.x0 - pad, r.y0 - pad, r.x1 + pad, r.y1 + pad}, {0, 0, width, height});
  }
  PixelRect clip(const ImVec4& c) const { return box(c.x, c.y, c.z, c.w, 0); }
  PixelRect triangle(const ImDrawVert& a, const ImDrawVert& b, const ImDrawVert& c) const {
    return box(std::min({a.pos.x, b.pos.x, c.pos.x}), std::min({a.pos.y, b.pos.y, c.pos.y}), std::max({a.pos.x, b.pos.x, c.pos.x}),
               std::max({a.pos.y, b.pos.y, c.pos.y}), 0);
  }
};

bool near(const PixelRect& a, const PixelRect& b) {
  return a.x0 <= b.x1 + kJoinGap && b.x0 <= a.x1 + kJoinGap && a.y0 <= b.y1 + kJoinGap && b.y0 <= a.y1 + kJoinGap;
}

bool same_vertex(const ImDrawVert& a, const ImDrawVert& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

bool UiDamage::CommandState::same_layout(const CommandState& o) const {
  return std::memcmp(&clip, &o.clip, sizeof clip) == 0 && texture == o.texture && elements == o.elements &&
         index_offset == o.index_offset && vertex_offset == o.vertex_offset && callback == o.callback;
}

bool UiDamage::changed_triangles(const ListState& before, const ListState& now, const ImDrawData& data, int fb_width,
                                 int fb_height, std::vector<PixelRect>* out) {
  if (before.order != now.order || before.vertices.size() != now.vertices.size() || before.indices != now.indices ||
      before.commands.size() != now.commands.size())
    return false;
  for (size_t k = 0; k < now.commands.size(); ++k)
    if (!now.commands[k].same_layout(before.commands[k]) || now.commands[k].callback) return false;
  const Frame frame{data.DisplayPos, data.FramebufferScale, fb_width, fb_height};
  std::vector<PixelRect> rects;
  PixelRect run;
  const auto add = [&](const PixelRect& r) {
    if (r.empty()) return;
    if (run.empty() || near(run, r)) {
      run = unite(run, r);
      return;
    }
    rects.push_back(run);
    run = r;
  };
  for (const CommandState& cmd : now.commands) {
    const PixelRect clip = frame.clip(cmd.clip);
    const bool redrawn_texture = cmd.version != before.commands[static_cast<size_t>(&cmd - now.commands.data())].version;
    for (unsigned e = 0; e + 2 < cmd.elements; e += 3) {
      size_t v[3];
      for (int i = 0; i < 3; ++i) {
        v[i] = static_cast<size_t>(now.indices[cmd.index_offset + e + i]) + cmd.vertex_offset;
        if (v[i] >= now.vertices.size()) return false;
      }
      const ImDrawVert *a = &now.vertices[v[0]], *b = &now.vertices[v[1]], *c = &now.vertices[v[2]];
      const ImDrawVert *pa = &before.vertices[v[0]], *pb = &before.vertices[v[1]], *pc = &before.vertices[v[2]];
      if (!redrawn_texture && same_vertex(*a, *pa) && same_vertex(*b, *pb) && same_vertex(*c, *pc)) continue;
      add(intersect(frame.triangle(*pa, *pb, *pc), clip));
      add(intersect(frame.triangle(*a, *b, *c), clip));
      if (rects.size() > kMaxRectsPerList) return false;
    }
  }
  if (!run.empty()) rects.push_back(run);
  out->insert(out->end(), rects.begin(), rects.end());
  return true;
}

std::vector<PixelRect> UiDamage::update(const ImDrawData* data, int fb_width, int fb_height, const TextureVersion& version) {
  const PixelRect screen{0, 0, fb_width, fb_height};
  std::vector<PixelRect> dirty;
  if (fb_width != width_ || fb_height != height_) full_ = true;
  width_ = fb_width;
  height_ = fb_height;
  for (auto& [list, state] : last_) state.seen = false;
  if (data) {
    const Frame frame{data->DisplayPos, data->FramebufferScale, fb_width, fb_height};
    for (int n = 0; n < data->CmdListsCount; ++n) {
      const ImDrawList* list = data->CmdLists[n];
      Hasher h;
      h.mix(static_cast<std::uint64_t>(n));
      h.bytes(list->VtxBuffer.Data, static_cast<size_t>(list->VtxBuffer.Size) * sizeof(ImDrawVert));
      h.bytes(list->IdxBuffer.Data, static_cast<size_t>(list->IdxBuffer.Size) * sizeof(ImDrawIdx));
      ListState now;
      now.order = n;
      now.seen = true;
      PixelRect rect;
      for (const ImDrawCmd& cmd : list->CmdBuffer) {
        CommandState c;
        c.clip = cmd.ClipRect;
        c.texture = reinterpret_cast<std::uintptr_t>(cmd.GetTexID());
        c.version = version ? version(c.texture) : 0;
        c.elements = cmd.ElemCount;
        c.index_offset = cmd.IdxOffset;
        c.vertex_offset = cmd.VtxOffset;
        c.callback = reinterpret_cast<std::uintptr_t>(cmd.UserCallback);
        h.bytes(&c.clip, sizeof c.clip);
        h.mix(c.texture);
        h.mix(c.version);
        h.mix((static_cast<std::uint64_t>(c.elements) << 32) ^ c.index_offset ^ (static_cast<std::uint64_t>(c.vertex_offset) << 20));
        h.mix(c.callback);
        rect = unite(rect, frame.clip(cmd.ClipRect));
        now.commands.push_back(c);
      }
      // A window's first commands clip to the whole display: its vertices bound it tighter.
      float vx0 = 1e30f, vy0 = 1e30f, vx1 = -1e30f, vy1 = -1e30f;
      for (const ImDrawVert& v : list->VtxBuffer) {
        vx0 = std::min(vx0, v.pos.x), vy0 = std::min(vy0, v.pos.y);
        vx1 = std::max(vx1, v.pos.x), vy1 = std::max(vy1, v.pos.y);
      }
      if (list->VtxBuffer.Size > 0) rect = intersect(rect, frame.box(vx0, vy0, vx1, vy1, 1));
      now.rect = rect;
      now.hash = h.h;
      auto [it, fresh] = last_.try_emplace(list);
      ListState& before = it->second;
      if (!fresh && before.hash == now.hash) {
        before.seen = true;
        continue;
      }
      now.vertices.assign(list->VtxBuffer.Data, list->VtxBuffer.Data + list->VtxBuffer.Size);
      now.indices.assign(list->IdxBuffer.Data, list->IdxBuffer.Data + list->IdxBuffer.Size);
      if (fresh || !changed_triangles(before, now, *data, fb_width, fb_height, &dirty)) {
        dirty.push_back(before.rect);  // where it was (empty when new) ...
        dirty.push_back(now.rect);     // ... and where it is
      }
      before = std::move(now);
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
  return make_disjoint(merge_rects(std::move(dirty), kMaxRects));
}

}  // namespace p2m::studio

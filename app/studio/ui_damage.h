// Which parts of the UI changed since the last drawn frame, read from ImGui's draw lists: a list
// whose vertices, indices, commands, textures and place in the order are those of last frame
// draws the same pixels. A list that kept its indices and commands but moved some vertices (a
// timeline cursor, a counter's digits) or samples a redrawn texture is redrawn only around those
// triangles, where they were and where they are; any other change redraws the list's rectangle.
// On llvmpipe the UI is fill-rate bound (1600x900 costs ~20 ms of CPU a frame), and most frames
// change a cursor, a number or a viewport, not the whole window.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include <imgui.h>

#include "app/studio/pixel_rects.h"

namespace p2m::studio {

class UiDamage {
 public:
  // A texture's content version (bumped when a viewport is redrawn into it); 0 for static ones.
  using TextureVersion = std::function<std::uint64_t(std::uintptr_t texture)>;
  // The rectangles to redraw this frame (empty: nothing changed), at most kMaxRects, not
  // overlapping. The whole framebuffer after invalidate() or a size change.
  std::vector<PixelRect> update(const ImDrawData* data, int fb_width, int fb_height, const TextureVersion& version);
  void invalidate() { full_ = true; }
  static constexpr int kMaxRects = 8;

 private:
  struct CommandState {  // what must match for last frame's triangles to be this frame's
    ImVec4 clip;
    std::uintptr_t texture = 0;
    std::uint64_t version = 0;
    unsigned elements = 0, index_offset = 0, vertex_offset = 0;
    std::uintptr_t callback = 0;
    bool same_layout(const CommandState& o) const;
  };
  struct ListState {
    std::uint64_t hash = 0;
    PixelRect rect;
    int order = -1;
    std::vector<ImDrawVert> vertices;
    std::vector<ImDrawIdx> indices;
    std::vector<CommandState> commands;
    bool seen = false;
  };
  // Rectangles around the triangles that differ between `before` and the list now; false when
  // the two cannot be compared triangle by triangle (another layout).
  static bool changed_triangles(const ListState& before, const ListState& now, const ImDrawData& data, int fb_width,
                                int fb_height, std::vector<PixelRect>* out);
  std::unordered_map<const ImDrawList*, ListState> last_;
  int width_ = 0, height_ = 0;
  bool full_ = true;
};

}  // namespace p2m::studio

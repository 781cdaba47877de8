// Which parts of the UI changed since the last drawn frame, read from ImGui's draw lists: a list
// whose vertices, indices, commands, textures and place in the order are those of last frame
// draws the same pixels, so only the rectangles of the lists that differ are rasterised again.
// On llvmpipe the UI is fill-rate bound (1600x900 costs ~20 ms of CPU a frame), and most frames
// change a timeline cursor, a counter or a viewport, not the whole window.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

struct ImDrawData;
struct ImDrawList;

namespace p2m::studio {

struct PixelRect {  // framebuffer pixels, origin top left, half-open [x0, x1) x [y0, y1)
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long long area() const { return empty() ? 0 : static_cast<long long>(x1 - x0) * (y1 - y0); }
};

class UiDamage {
 public:
  // A texture's content version (bumped when a viewport is redrawn into it); 0 for static ones.
  using TextureVersion = std::function<std::uint64_t(std::uintptr_t texture)>;
  // The rectangles to redraw this frame (empty: nothing changed), at most kMaxRects, merged
  // where they overlap. The whole framebuffer after invalidate() or a size change.
  std::vector<PixelRect> update(const ImDrawData* data, int fb_width, int fb_height, const TextureVersion& version);
  void invalidate() { full_ = true; }
  static constexpr int kMaxRects = 6;

 private:
  struct ListState {
    std::uint64_t hash = 0;
    PixelRect rect;
    bool seen = false;
  };
  std::unordered_map<const ImDrawList*, ListState> last_;
  int width_ = 0, height_ = 0;
  bool full_ = true;
};

// Merges touching rectangles whose bounding box wastes little (<= 10 % over their areas); more
// than `max_rects` left become their bounding box.
std::vector<PixelRect> merge_rects(std::vector<PixelRect> rects, int max_rects);

}  // namespace p2m::studio

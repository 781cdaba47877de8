// Rectangles of framebuffer pixels, and the set operations the UI's partial redraw needs: the
// rectangles it redraws must not overlap, or a blended pixel in two of them is blended twice.
#pragma once

#include <vector>

namespace p2m::studio {

struct PixelRect {  // framebuffer pixels, origin top left, half-open [x0, x1) x [y0, y1)
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long long area() const { return empty() ? 0 : static_cast<long long>(x1 - x0) * (y1 - y0); }
  bool operator==(const PixelRect&) const = default;
};

// The pixels a shape spanning [x0, x1] x [y0, y1] (in pixels) can cover: GL covers a pixel whose
// centre is inside, so floor and ceil hold all of them.
PixelRect covering(float x0, float y0, float x1, float y1);
PixelRect unite(const PixelRect& a, const PixelRect& b);  // the bounding box; an empty side adds nothing
PixelRect intersect(const PixelRect& a, const PixelRect& b);
// a without b: at most four rectangles (bands above and below, pieces left and right).
std::vector<PixelRect> subtract(const PixelRect& a, const PixelRect& b);
// The same pixels as `rects`, as rectangles that do not overlap (later ones lose what earlier cover).
std::vector<PixelRect> make_disjoint(const std::vector<PixelRect>& rects);

// Merges touching rectangles whose bounding box wastes little (<= 10 % over their areas); while
// more than `max_rects` are left, the pair whose box adds the fewest pixels is merged. Overlaps
// may remain: make_disjoint after.
std::vector<PixelRect> merge_rects(std::vector<PixelRect> rects, int max_rects);

}  // namespace p2m::studio

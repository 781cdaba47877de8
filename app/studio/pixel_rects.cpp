#include "app/studio/pixel_rects.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace p2m::studio {

namespace {

bool touch(const PixelRect& a, const PixelRect& b) { return a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1; }

}  // namespace

PixelRect covering(float x0, float y0, float x1, float y1) {
  return {static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)), static_cast<int>(std::ceil(x1)),
          static_cast<int>(std::ceil(y1))};
}

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect intersect(const PixelRect& a, const PixelRect& b) {
  const PixelRect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  return r.empty() ? PixelRect{} : r;
}

std::vector<PixelRect> subtract(const PixelRect& a, const PixelRect& b) {
  const PixelRect cut = intersect(a, b);
  if (a.empty()) return {};
  if (cut.empty()) return {a};
  std::vector<PixelRect> out;
  const auto keep = [&](const PixelRect& r) {
    if (!r.empty()) out.push_back(r);
  };
  keep({a.x0, a.y0, a.x1, cut.y0});      // above
  keep({a.x0, cut.y1, a.x1, a.y1});      // below
  keep({a.x0, cut.y0, cut.x0, cut.y1});  // left
  keep({cut.x1, cut.y0, a.x1, cut.y1});  // right
  return out;
}

std::vector<PixelRect> make_disjoint(const std::vector<PixelRect>& rects) {
  std::vector<PixelRect> out;
  for (const PixelRect& r : rects) {
    std::vector<PixelRect> pieces = {r};
    for (const PixelRect& kept : out) {
      std::vector<PixelRect> next;
      for (const PixelRect& p : pieces)
        for (const PixelRect& q : subtract(p, kept)) next.push_back(q);
      pieces = std::move(next);
    }
    for (const PixelRect& p : pieces)
      if (!p.empty()) out.push_back(p);
  }
  return out;
}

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
  while (static_cast<int>(rects.size()) > std::max(1, max_rects)) {
    size_t bi = 0, bj = 1;
    long long best = std::numeric_limits<long long>::max();
    for (size_t i = 0; i < rects.size(); ++i)
      for (size_t j = i + 1; j < rects.size(); ++j)
        if (const long long added = unite(rects[i], rects[j]).area() - rects[i].area() - rects[j].area(); added < best)
          best = added, bi = i, bj = j;
    rects[bi] = unite(rects[bi], rects[bj]);
    rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(bj));
  }
  return rects;
}

}  // namespace p2m::studio

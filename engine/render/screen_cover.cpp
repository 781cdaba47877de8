#include "engine/render/screen_cover.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace p2m::render {
namespace {

constexpr float kPadPx = 2.0f;  // lines' width and the multisample pattern around every edge

// Pieces of geometry, each the convex hull of a few projected points, gathered per band.
class Cover {
 public:
  Cover(const glm::mat4& view_proj, int width, int height, int band_rows)
      : view_proj_(view_proj), width_(width), height_(height), band_rows_(band_rows),
        lo_((height + band_rows - 1) / band_rows, 1e30f), hi_(lo_.size(), -1e30f) {}

  // The pixel position of `p`; false (and the whole viewport from then on) behind the near plane.
  bool project(glm::vec3 p, glm::vec2* out) {
    const glm::vec4 c = view_proj_ * glm::vec4(p, 1.0f);
    if (!(c.w > 1e-6f) || c.z < -c.w) {
      whole_ = true;
      return false;
    }
    const glm::vec2 ndc = glm::vec2(c) / c.w;
    *out = {(ndc.x * 0.5f + 0.5f) * static_cast<float>(width_), (ndc.y * 0.5f + 0.5f) * static_cast<float>(height_)};
    return true;
  }
  void add_points(std::initializer_list<glm::vec3> points) {
    glm::vec2 px[3];
    int n = 0;
    for (const glm::vec3& p : points)
      if (!project(p, &px[n++])) return;
    add_hull(px, n);
  }
  // The screen box of a world box: its eight corners projected.
  bool box_on_screen(glm::vec3 lo, glm::vec3 hi, glm::vec2* min, glm::vec2* max) {
    *min = glm::vec2(1e30f);
    *max = glm::vec2(-1e30f);
    for (int i = 0; i < 8; ++i) {
      glm::vec2 p;
      if (!project(box_corner(lo, hi, i), &p)) return false;
      *min = glm::min(*min, p);
      *max = glm::max(*max, p);
    }
    return true;
  }
  void add_box(glm::vec3 lo, glm::vec3 hi) {
    glm::vec2 a, b;
    if (!box_on_screen(lo, hi, &a, &b)) return;
    const glm::vec2 corners[] = {a, {b.x, a.y}, b, {a.x, b.y}};
    add_hull(corners, 4);
  }
  // A tapered tube between two balls lies in the hull of the balls' screen boxes.
  void add_capsule(glm::vec3 from, float r_from, glm::vec3 to, float r_to) {
    glm::vec2 a0, a1, b0, b1;
    if (!box_on_screen(from - glm::vec3(r_from), from + glm::vec3(r_from), &a0, &a1) ||
        !box_on_screen(to - glm::vec3(r_to), to + glm::vec3(r_to), &b0, &b1))
      return;
    const glm::vec2 corners[] = {a0, {a1.x, a0.y}, a1, {a0.x, a1.y}, b0, {b1.x, b0.y}, b1, {b0.x, b1.y}};
    add_hull(corners, 8);
  }
  void mark_whole() { whole_ = true; }

  std::vector<PixelRect> bands() const {
    if (whole_) return {{0, 0, width_, height_}};
    std::vector<PixelRect> out;
    for (size_t b = 0; b < lo_.size(); ++b) {
      if (lo_[b] > hi_[b]) continue;
      const int y0 = static_cast<int>(b) * band_rows_, y1 = std::min(height_, y0 + band_rows_);
      const PixelRect r{clamp_x(std::floor(lo_[b] - kPadPx)), y0, clamp_x(std::ceil(hi_[b] + kPadPx)), y1};
      if (r.empty()) continue;
      if (!out.empty() && out.back().y1 == y0 && out.back().x0 == r.x0 && out.back().x1 == r.x1) out.back().y1 = y1;
      else out.push_back(r);
    }
    return out;
  }
  PixelRect bounds() const {
    if (whole_) return {0, 0, width_, height_};
    PixelRect r{width_, height_, 0, 0};
    for (const PixelRect& b : bands()) r = {std::min(r.x0, b.x0), std::min(r.y0, b.y0), std::max(r.x1, b.x1), std::max(r.y1, b.y1)};
    return r.empty() ? PixelRect{} : r;
  }

 private:
  int clamp_x(float x) const { return static_cast<int>(std::clamp(x, 0.0f, static_cast<float>(width_))); }

  // The convex hull of `p` crosses band b's rows (padded) where some segment between two of its
  // points does: the hull's boundary is made of such segments, and its widest points in any
  // slab lie on the boundary.
  void add_hull(const glm::vec2* p, int n) {
    float ymin = 1e30f, ymax = -1e30f;
    for (int i = 0; i < n; ++i) ymin = std::min(ymin, p[i].y), ymax = std::max(ymax, p[i].y);
    const int bands = static_cast<int>(lo_.size());
    const int first = std::clamp(static_cast<int>(std::floor((ymin - kPadPx) / band_rows_)), 0, bands);
    const int last = std::clamp(static_cast<int>(std::floor((ymax + kPadPx) / band_rows_)), -1, bands - 1);
    for (int b = first; b <= last; ++b) {
      const float s0 = static_cast<float>(b * band_rows_) - kPadPx, s1 = static_cast<float>((b + 1) * band_rows_) + kPadPx;
      for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) add_segment_in_slab(p[i], p[j], s0, s1, b);
    }
  }
  void add_segment_in_slab(glm::vec2 a, glm::vec2 c, float s0, float s1, int b) {
    float t0 = 0, t1 = 1;
    if (a.y == c.y) {
      if (a.y < s0 || a.y > s1) return;
    } else {
      t0 = (s0 - a.y) / (c.y - a.y);
      t1 = (s1 - a.y) / (c.y - a.y);
      if (t0 > t1) std::swap(t0, t1);
      t0 = std::max(t0, 0.0f);
      t1 = std::min(t1, 1.0f);
      if (t0 > t1) return;
    }
    for (float t : {t0, t1}) {
      const float x = a.x + (c.x - a.x) * t;
      lo_[b] = std::min(lo_[b], x);
      hi_[b] = std::max(hi_[b], x);
    }
  }

  glm::mat4 view_proj_;
  int width_, height_, band_rows_;
  std::vector<float> lo_, hi_;  // per band, the x-range touched so far
  bool whole_ = false;
};

void add_meshes(const Scene& scene, Cover& c) {
  for (const MeshInstance& mi : scene.meshes) {
    if (mi.bounds.empty()) c.mark_whole();
    else c.add_box(mi.bounds.lo, mi.bounds.hi);
  }
}

}  // namespace

std::vector<PixelRect> content_bands(const Scene& scene, const glm::mat4& view_proj, int width, int height) {
  Cover c(view_proj, width, height, kCoverBandRows);
  for (const auto* triangles : {&scene.ground_triangles, &scene.path_triangles})
    for (size_t i = 0; i + 2 < triangles->size(); i += 3)
      c.add_points({(*triangles)[i].position, (*triangles)[i + 1].position, (*triangles)[i + 2].position});
  for (size_t i = 0; i + 1 < scene.ground_lines.size(); i += 2)
    c.add_points({scene.ground_lines[i].position, scene.ground_lines[i + 1].position});
  for (const DiscInstance& d : scene.footprints) c.add_box(d.centre - glm::vec3(d.radius), d.centre + glm::vec3(d.radius));
  for (const BoneInstance& b : scene.bones) c.add_capsule(b.from, b.radius_from, b.to, b.radius_to);
  for (const SphereInstance& j : scene.joints) c.add_box(j.centre - glm::vec3(j.radius), j.centre + glm::vec3(j.radius));
  add_meshes(scene, c);
  return c.bands();
}

PixelRect mesh_rect(const Scene& scene, const glm::mat4& view_proj, int width, int height) {
  if (scene.meshes.empty()) return {};
  Cover c(view_proj, width, height, height);  // one band: the bounding rectangle
  add_meshes(scene, c);
  return c.bounds();
}

}  // namespace p2m::render

// content_bands and mesh_rect (screen_cover.h) against the camera's own projection: every piece of
// geometry lands inside the rectangles, a stage seen in perspective costs less than its bounding
// box, and what cannot be bounded gives the whole viewport.
#include <doctest/doctest.h>

#include <vector>

#include "engine/render/camera.h"
#include "engine/render/screen_cover.h"

using namespace p2m::render;

namespace {

constexpr int kWidth = 1280, kHeight = 720;

Camera looking_at_stage() {
  Camera c;
  Bounds b;
  b.lo = glm::vec3(-3, 0, -2);
  b.hi = glm::vec3(3, 1.5f, 2);
  c.frame(b, static_cast<float>(kWidth) / kHeight);
  return c;
}

glm::mat4 view_proj(const Camera& c) { return c.projection(static_cast<float>(kWidth) / kHeight) * c.view(); }

// Camera::project's pixel (y down from the top) in window coordinates (y up from the bottom).
glm::vec2 window_px(const Camera& c, glm::vec3 p) {
  const glm::vec2 q = c.project(p, kWidth, kHeight);
  return {q.x, static_cast<float>(kHeight) - q.y};
}

bool inside_some(const std::vector<PixelRect>& rects, glm::vec2 p) {
  for (const PixelRect& r : rects)
    if (p.x >= r.x0 && p.x <= r.x1 && p.y >= r.y0 && p.y <= r.y1) return true;
  return false;
}

long long area(const std::vector<PixelRect>& rects) {
  long long a = 0;
  for (const PixelRect& r : rects) a += static_cast<long long>(r.x1 - r.x0) * (r.y1 - r.y0);
  return a;
}

// A stage of two triangles, a bone and a joint over it, and points sampled on each of them.
Scene stage_scene(std::vector<glm::vec3>* samples) {
  Scene s;
  const glm::vec3 q[] = {{-3, 0, -2}, {3, 0, -2}, {3, 0, 2}, {-3, 0, 2}};
  for (int k : {0, 1, 2, 0, 2, 3}) s.ground_triangles.push_back({q[k], glm::vec4(1)});
  s.bones.push_back({glm::vec3(-1, 0.2f, 0), 0.05f, glm::vec3(-0.5f, 1.4f, 0.3f), 0.04f, glm::vec4(1)});
  s.joints.push_back({glm::vec3(-0.5f, 1.4f, 0.3f), 0.06f, glm::vec4(1)});
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const float u = i / 20.0f, v = j / 20.0f;
      samples->push_back(q[0] + (q[1] - q[0]) * u + (q[3] - q[0]) * v);  // the stage, corners included
    }
  for (int i = 0; i <= 20; ++i) {
    const float t = i / 20.0f;
    samples->push_back(glm::mix(s.bones[0].from, s.bones[0].to, t));  // the bone's axis
  }
  for (const glm::vec3 d : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)})
    for (float sign : {-1.0f, 1.0f}) samples->push_back(s.joints[0].centre + sign * s.joints[0].radius * d);
  return s;
}

}  // namespace

TEST_CASE("content bands hold every point of the stage, the bone and the joint, projected by the camera") {
  const Camera c = looking_at_stage();
  std::vector<glm::vec3> samples;
  const Scene s = stage_scene(&samples);
  const std::vector<PixelRect> bands = content_bands(s, view_proj(c), kWidth, kHeight);
  REQUIRE(!bands.empty());
  int outside = 0;
  for (const glm::vec3& p : samples) outside += !inside_some(bands, window_px(c, p));
  CHECK(outside == 0);
  for (const PixelRect& r : bands) {
    CHECK(!r.empty());
    CHECK(r.x0 >= 0);
    CHECK(r.x1 <= kWidth);
    CHECK(r.y0 >= 0);
    CHECK(r.y1 <= kHeight);
    CHECK(r.y0 % kCoverBandRows == 0);
  }
  for (size_t i = 1; i < bands.size(); ++i) CHECK(bands[i].y0 >= bands[i - 1].y1);  // bottom to top, disjoint
}

TEST_CASE("a stage seen in perspective is resolved over less than its bounding box") {
  const Camera c = looking_at_stage();
  std::vector<glm::vec3> samples;
  Scene s = stage_scene(&samples);
  s.bones.clear();
  s.joints.clear();
  const std::vector<PixelRect> bands = content_bands(s, view_proj(c), kWidth, kHeight);
  glm::vec2 lo(1e9f), hi(-1e9f);
  for (const PixelRect& r : bands) lo = glm::min(lo, glm::vec2(r.x0, r.y0)), hi = glm::max(hi, glm::vec2(r.x1, r.y1));
  const double box = static_cast<double>(hi.x - lo.x) * (hi.y - lo.y);
  CHECK(area(bands) < 0.9 * box);
  CHECK(area(bands) > 0);
}

TEST_CASE("geometry behind the eye, or a mesh without bounds, gives the whole viewport") {
  const Camera c = looking_at_stage();
  Scene s;
  const glm::vec3 behind = c.eye() + (c.eye() - c.target);
  for (int k = 0; k < 3; ++k) s.ground_triangles.push_back({behind + glm::vec3(k, 0, 0), glm::vec4(1)});
  CHECK(content_bands(s, view_proj(c), kWidth, kHeight) == std::vector<PixelRect>{{0, 0, kWidth, kHeight}});
  Scene m;
  m.meshes.emplace_back();  // bounds empty: unknown
  CHECK(content_bands(m, view_proj(c), kWidth, kHeight) == std::vector<PixelRect>{{0, 0, kWidth, kHeight}});
  CHECK(mesh_rect(m, view_proj(c), kWidth, kHeight) == PixelRect{0, 0, kWidth, kHeight});
}

TEST_CASE("the meshes' rectangle holds every corner of their bounds, and is empty without meshes") {
  const Camera c = looking_at_stage();
  Scene s;
  CHECK(mesh_rect(s, view_proj(c), kWidth, kHeight).empty());
  MeshInstance mi;
  mi.bounds.lo = glm::vec3(0.5f, 0, -0.5f);
  mi.bounds.hi = glm::vec3(1.5f, 1.2f, 0.5f);
  s.meshes.push_back(mi);
  const PixelRect r = mesh_rect(s, view_proj(c), kWidth, kHeight);
  REQUIRE(!r.empty());
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p{(i & 1) ? mi.bounds.hi.x : mi.bounds.lo.x, (i & 2) ? mi.bounds.hi.y : mi.bounds.lo.y,
                      (i & 4) ? mi.bounds.hi.z : mi.bounds.lo.z};
    CHECK(inside_some({r}, window_px(c, p)));
  }
  CHECK(r.x1 - r.x0 < kWidth / 2);  // the mesh's own rectangle, not the viewport
}

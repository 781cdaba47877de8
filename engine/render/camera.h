// An orbit camera (Y up): look-at a target from azimuth/elevation/distance, perspective,
// orbit/pan/zoom for the GUI, auto-framing of a box, and project(world) -> pixel for tests.
#pragma once

#include <glm/glm.hpp>

namespace p2m::render {

// Corner i (0..7) of the box [lo, hi]: bit 0 picks x, bit 1 y, bit 2 z from hi, else from lo.
inline glm::vec3 box_corner(glm::vec3 lo, glm::vec3 hi, int i) {
  return {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
}

struct Bounds {
  glm::vec3 lo{1e30f};
  glm::vec3 hi{-1e30f};
  bool empty() const { return lo.x > hi.x; }
  void add(glm::vec3 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(glm::vec3 p, float radius) {
    add(p - glm::vec3(radius));
    add(p + glm::vec3(radius));
  }
  void add(const Bounds& b) {
    if (!b.empty()) add(b.lo), add(b.hi);
  }
  glm::vec3 centre() const { return (lo + hi) * 0.5f; }
  glm::vec3 size() const { return hi - lo; }
  glm::vec3 corner(int i) const { return box_corner(lo, hi, i); }
};

class Camera {
 public:
  glm::vec3 target{0, 0, 0};
  float distance = 5;
  float azimuth_rad = 0.4f;     // about +Y, 0 looks along -Z (camera on +Z)
  float elevation_rad = 0.3f;   // above the ground plane
  float fov_y_rad = 0.7f;
  float near_plane = 0.05f;
  float far_plane = 100;

  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
  // Pixel coordinates of a world point: x right, y down from the top-left corner, pixel
  // centres at +0.5. `depth_out` (optional) gets the view-space distance in front of the eye.
  glm::vec2 project(glm::vec3 world, int width, int height, float* depth_out = nullptr) const;

  // GUI gestures: angles in radians, pan in fractions of the view height, zoom > 1 moves closer.
  void orbit(float d_azimuth_rad, float d_elevation_rad);
  void pan(float dx_view_heights, float dy_view_heights);
  void zoom(float factor);

  // Keeps the angles and places target/distance so that every corner of `box` lands inside
  // the picture with `margin` (fraction of the half extent) to spare; sets near/far to fit.
  void frame(const Bounds& box, float aspect, float margin = 0.08f);
};

}  // namespace p2m::render

// Orbit camera maths. Framing solves, per box corner, the distance at which it just touches
// the edge of the view frustum, so the fit is tight for any aspect ratio.
#include "engine/render/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace p2m::render {

namespace {
constexpr float kMaxElevation = 1.55f;  // just short of straight down, where look-at degenerates

// Unit vector from the target towards the eye.
glm::vec3 back_direction(float azimuth, float elevation) {
  return {std::cos(elevation) * std::sin(azimuth), std::sin(elevation), std::cos(elevation) * std::cos(azimuth)};
}
}  // namespace

glm::vec3 Camera::eye() const { return target + back_direction(azimuth_rad, elevation_rad) * distance; }

glm::mat4 Camera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(fov_y_rad, aspect, near_plane, far_plane);
}

glm::vec2 Camera::project(glm::vec3 world, int width, int height, float* depth_out) const {
  const glm::vec4 v = view() * glm::vec4(world, 1);
  if (depth_out) *depth_out = -v.z;
  const glm::vec4 c = projection(static_cast<float>(width) / static_cast<float>(height)) * v;
  const glm::vec2 ndc = glm::vec2(c) / c.w;
  return {(ndc.x * 0.5f + 0.5f) * width, (0.5f - ndc.y * 0.5f) * height};
}

void Camera::orbit(float d_azimuth_rad, float d_elevation_rad) {
  azimuth_rad = std::remainder(azimuth_rad + d_azimuth_rad, 2.0f * 3.14159265f);
  elevation_rad = std::clamp(elevation_rad + d_elevation_rad, -kMaxElevation, kMaxElevation);
}

void Camera::pan(float dx_view_heights, float dy_view_heights) {
  const glm::mat4 v = view();
  const glm::vec3 right(v[0][0], v[1][0], v[2][0]);
  const glm::vec3 up(v[0][1], v[1][1], v[2][1]);
  const float view_height = 2.0f * distance * std::tan(fov_y_rad * 0.5f);
  target += (right * dx_view_heights + up * dy_view_heights) * view_height;
}

void Camera::zoom(float factor) {
  if (factor > 0) distance = std::max(distance / factor, 1e-4f);
}

void Camera::frame(const Bounds& box, float aspect, float margin) {
  if (box.empty()) return;
  target = box.centre();
  const glm::vec3 back = back_direction(azimuth_rad, elevation_rad);
  const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
  const glm::vec3 up = glm::cross(back, right);
  const float tan_v = std::tan(fov_y_rad * 0.5f) * (1.0f - margin);
  const float tan_h = tan_v * aspect;
  // A corner at (x, y, z) in camera axes (z towards the eye) sits inside the frustum when the
  // eye is at least z + |x| / tan_h and z + |y| / tan_v away from the target.
  float d = 1e-4f, radius = 0;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 r = box.corner(i) - target;
    const float x = glm::dot(r, right), y = glm::dot(r, up), z = glm::dot(r, back);
    d = std::max({d, z + std::abs(x) / tan_h, z + std::abs(y) / tan_v});
    radius = std::max(radius, glm::length(r));
  }
  distance = d;
  near_plane = std::max(d - radius * 1.5f, d * 0.01f);
  far_plane = d + radius * 4.0f + 1e-3f;
}

}  // namespace p2m::render

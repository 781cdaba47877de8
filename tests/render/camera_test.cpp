// Camera maths against hand computations: projection of the target and of a point on the
// camera's right, framing that fits a box tightly, orbit and zoom.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "engine/render/camera.h"

using namespace p2m::render;

TEST_CASE("the target projects to the image centre and a point on the right to the right") {
  Camera c;
  c.target = {1, 2, 3};
  c.azimuth_rad = 0;  // eye on +Z of the target, looking along -Z; +X is to the right
  c.elevation_rad = 0;
  c.distance = 10;
  const glm::vec2 centre = c.project(c.target, 200, 100);
  CHECK(centre.x == doctest::Approx(100));
  CHECK(centre.y == doctest::Approx(50));
  // One unit right at distance 10: tan = 0.1, half height spans tan(fov/2); pixels per unit
  // of tangent is (height / 2) / tan(fov / 2).
  const glm::vec2 right = c.project(c.target + glm::vec3(1, 0, 0), 200, 100);
  CHECK(right.x == doctest::Approx(100 + 0.1 * 50 / std::tan(c.fov_y_rad / 2)).epsilon(1e-4));
  const glm::vec2 up = c.project(c.target + glm::vec3(0, 1, 0), 200, 100);
  CHECK(up.y < 50);  // image y grows downwards
}

TEST_CASE("framing puts every corner of the box inside the picture and one near an edge") {
  Bounds b;
  b.add({-3, 0, -1});
  b.add({5, 2, 4});
  for (float aspect : {16.0f / 9.0f, 0.5f}) {
    Camera c;
    const int w = static_cast<int>(400 * aspect), h = 400;
    c.frame(b, aspect, 0.1f);
    float closest_edge = 1e9f;
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 p((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
      float depth = 0;
      const glm::vec2 px = c.project(p, w, h, &depth);
      CHECK(depth > c.near_plane);
      CHECK(depth < c.far_plane);
      CHECK(px.x >= 0);
      CHECK(px.x <= w);
      CHECK(px.y >= 0);
      CHECK(px.y <= h);
      closest_edge = std::min({closest_edge, px.x, w - px.x, px.y, h - px.y});
    }
    // The 10% margin leaves about 5% of the image size free at the tightest edge.
    CHECK(closest_edge < 0.08f * std::min(w, h));
  }
}

TEST_CASE("orbit keeps target and distance; zoom divides the distance") {
  Camera c;
  c.target = {1, 0, 0};
  c.distance = 4;
  c.orbit(1.0f, 0.2f);
  CHECK(glm::length(c.eye() - c.target) == doctest::Approx(4));
  c.orbit(0, 10);  // clamped short of the pole
  CHECK(c.elevation_rad < 1.5708f);
  c.zoom(2);
  CHECK(c.distance == doctest::Approx(2));
  c.pan(0.5f, 0);
  CHECK(c.target.x != doctest::Approx(1));
}

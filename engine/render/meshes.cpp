// Generating the unit meshes; small, so they are rebuilt at renderer creation.
#include "engine/render/meshes.h"
#include "engine/check.h"

#include <cmath>
#include <iterator>

namespace p2m::render {

namespace {
constexpr float kTwoPi = 6.28318530718f;

void push(MeshData& m, float x, float y, float z, float nx, float ny, float nz) {
  m.vertices.insert(m.vertices.end(), {x, y, z, nx, ny, nz});
}
}  // namespace

MeshData unit_sphere(int rings, int segments) {
  P2M_CHECK(rings >= 2 && segments >= 3, "unit_sphere needs at least 2 rings and 3 segments");
  MeshData m;
  for (int r = 0; r <= rings; ++r) {
    const float polar = 3.14159265359f * static_cast<float>(r) / rings;  // 0 at +Y
    for (int s = 0; s <= segments; ++s) {
      const float a = kTwoPi * static_cast<float>(s) / segments;
      const float x = std::sin(polar) * std::sin(a), y = std::cos(polar), z = std::sin(polar) * std::cos(a);
      push(m, x, y, z, x, y, z);
    }
  }
  const auto idx = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      // Seen from outside, going down a ring (r+1) and along s (increasing angle) is CCW. At the
      // poles one of the two has two corners on the pole: it covers nothing, and llvmpipe would
      // still set it up (a tenth of the sphere's triangles at 10 rings).
      if (r != rings - 1) m.indices.insert(m.indices.end(), {idx(r, s), idx(r + 1, s), idx(r + 1, s + 1)});
      if (r != 0) m.indices.insert(m.indices.end(), {idx(r, s), idx(r + 1, s + 1), idx(r, s + 1)});
    }
  return m;
}

namespace {

// Whether a polygon of `segments` inscribed in a circle of `radius_px` strays from it by at most
// kSphereTolerancePx.
bool close_enough(float radius_px, int segments) {
  return radius_px * (1.0f - std::cos(3.14159265359f / static_cast<float>(segments))) <= kSphereTolerancePx;
}

// The first of `count` levels whose segments keep a circle of `radius_px` within tolerance; the last
// serves every larger one.
template <class Segments>
int first_close_level(float radius_px, int count, Segments segments) {
  for (int level = 0; level + 1 < count; ++level)
    if (close_enough(radius_px, segments(level))) return level;
  return count - 1;
}

}  // namespace

int sphere_level(float radius_px) {
  static_assert(std::size(kSphereLevels) == kSphereLevelCount);
  return first_close_level(radius_px, kSphereLevelCount, [](int l) { return kSphereLevels[l].segments; });
}

int tube_level(float radius_px) {
  static_assert(std::size(kTubeLevels) == kTubeLevelCount);
  return first_close_level(radius_px, kTubeLevelCount, [](int l) { return kTubeLevels[l]; });
}

MeshData unit_tube(int segments) {
  P2M_CHECK(segments >= 3, "unit_tube needs at least 3 segments");
  MeshData m;
  for (int end = 0; end <= 1; ++end)
    for (int s = 0; s <= segments; ++s) {
      const float a = kTwoPi * static_cast<float>(s) / segments;
      push(m, std::sin(a), static_cast<float>(end), std::cos(a), std::sin(a), 0, std::cos(a));
    }
  const auto idx = [&](int end, int s) { return static_cast<std::uint32_t>(end * (segments + 1) + s); };
  for (int s = 0; s < segments; ++s) {
    m.indices.insert(m.indices.end(), {idx(0, s), idx(0, s + 1), idx(1, s + 1)});
    m.indices.insert(m.indices.end(), {idx(0, s), idx(1, s + 1), idx(1, s)});
  }
  return m;
}

MeshData unit_disc(int segments) {
  P2M_CHECK(segments >= 3, "unit_disc needs at least 3 segments");
  MeshData m;
  push(m, 0, 0, 0, 0, 1, 0);
  for (int s = 0; s <= segments; ++s) {
    const float a = kTwoPi * static_cast<float>(s) / segments;
    push(m, std::sin(a), 0, std::cos(a), 0, 1, 0);
  }
  for (int s = 1; s <= segments; ++s)
    m.indices.insert(m.indices.end(), {0u, static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s + 1)});
  return m;
}

}  // namespace p2m::render

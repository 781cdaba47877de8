// The unit meshes: normals of unit length pointing outwards, triangles wound counter-clockwise
// seen from outside (the renderer culls back faces).
#include <doctest/doctest.h>

#include <cmath>

#include <glm/glm.hpp>

#include "engine/render/meshes.h"

using namespace p2m::render;

namespace {
glm::vec3 pos(const MeshData& m, std::uint32_t i) { return {m.vertices[i * 6], m.vertices[i * 6 + 1], m.vertices[i * 6 + 2]}; }
glm::vec3 nrm(const MeshData& m, std::uint32_t i) { return {m.vertices[i * 6 + 3], m.vertices[i * 6 + 4], m.vertices[i * 6 + 5]}; }

// Fraction of non-degenerate triangles whose geometric normal agrees with the vertex normals.
double outward_fraction(const MeshData& m) {
  int good = 0, total = 0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const auto a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    const glm::vec3 n = glm::cross(pos(m, b) - pos(m, a), pos(m, c) - pos(m, a));
    if (glm::length(n) < 1e-7f) continue;  // the sphere's poles
    ++total;
    good += glm::dot(n, nrm(m, a) + nrm(m, b) + nrm(m, c)) > 0;
  }
  return total ? static_cast<double>(good) / total : 0;
}
}  // namespace

TEST_CASE("the unit sphere has unit outward normals and outward-facing triangles") {
  const MeshData s = unit_sphere(8, 12);
  for (int i = 0; i < s.vertex_count(); ++i) {
    CHECK(glm::length(nrm(s, i)) == doctest::Approx(1).epsilon(1e-5));
    CHECK(glm::length(pos(s, i)) == doctest::Approx(1).epsilon(1e-5));
  }
  CHECK(outward_fraction(s) == 1.0);
}

TEST_CASE("the unit sphere has no degenerate triangles: two per quad, one per pole quad") {
  const MeshData s = unit_sphere(8, 12);
  CHECK(s.indices.size() == static_cast<size_t>(3 * (2 * 8 * 12 - 2 * 12)));
  for (size_t t = 0; t + 2 < s.indices.size(); t += 3) {
    const glm::vec3 a = pos(s, s.indices[t]), b = pos(s, s.indices[t + 1]), c = pos(s, s.indices[t + 2]);
    CHECK(glm::length(glm::cross(b - a, c - a)) > 1e-3f);
  }
}

namespace {

// Levels grow finer with the radius, and every radius a level serves (all but the last's) keeps the
// silhouette of a polygon of its segments within kSphereTolerancePx of the circle.
template <class LevelOf, class SegmentsOf>
void check_levels(LevelOf level_of, int count, SegmentsOf segments_of) {
  int previous = 0;
  for (float r = 0.25f; r < 400.0f; r *= 1.1f) {
    CAPTURE(r);
    const int level = level_of(r);
    REQUIRE(level >= 0);
    REQUIRE(level < count);
    CHECK(level >= previous);
    previous = level;
    if (level + 1 < count)
      CHECK(r * (1.0f - std::cos(3.14159265f / static_cast<float>(segments_of(level)))) <= kSphereTolerancePx + 1e-6f);
  }
  CHECK(level_of(1.0f) == 0);
  CHECK(level_of(1e30f) == count - 1);
}

}  // namespace

TEST_CASE("a joint sphere's level keeps its silhouette within a third of a pixel; big spheres get the finest") {
  check_levels(sphere_level, kSphereLevelCount, [](int l) { return kSphereLevels[l].segments; });
  CHECK(kSphereLevels[kSphereLevelCount - 1].rings == 10);
  CHECK(kSphereLevels[kSphereLevelCount - 1].segments == 16);
}

TEST_CASE("a bone's tube level keeps its silhouette within a third of a pixel; big tubes get the old 14 segments") {
  check_levels(tube_level, kTubeLevelCount, [](int l) { return kTubeLevels[l]; });
  CHECK(kTubeLevels[kTubeLevelCount - 1] == 14);
}

TEST_CASE("the tube spans y in [0, 1] with radial normals and outward triangles; the disc faces up") {
  const MeshData t = unit_tube(10);
  for (int i = 0; i < t.vertex_count(); ++i) {
    CHECK((pos(t, i).y == 0.0f || pos(t, i).y == 1.0f));
    CHECK(nrm(t, i).y == 0.0f);
  }
  CHECK(outward_fraction(t) == 1.0);
  const MeshData d = unit_disc(10);
  CHECK(outward_fraction(d) == 1.0);
  CHECK(d.indices.size() == 30);
}

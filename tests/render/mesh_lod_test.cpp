// Levels of detail built by meshoptimizer (engine/render/mesh_lod.h), checked against geometry we
// know: a fine sphere's coarser levels stay within their stated error of the true sphere, a flat
// grid keeps its exact area (no holes, borders in place), and a level is chosen by its error in
// pixels. The library itself is opened at run time, and a missing one is one clear line.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "engine/render/mesh_lod.h"
#include "engine/render/meshopt_library.h"

using namespace p2m;
using namespace p2m::render;

namespace {

struct TestMesh {
  std::vector<float> positions;
  std::vector<std::uint32_t> indices;
  glm::vec3 vertex(std::uint32_t i) const { return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]}; }
};

// A unit sphere of rings x segments quads (two triangles each, fans at the poles), closed.
TestMesh sphere(int rings, int segments) {
  TestMesh m;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = M_PI * r / rings, phi = 2 * M_PI * s / segments;
      m.positions.insert(m.positions.end(), {static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::cos(theta)),
                                             static_cast<float>(std::sin(theta) * std::sin(phi))});
    }
  const auto at = [&](int r, int s) { return static_cast<std::uint32_t>(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      // Pole rows collapse to one point: only their non-degenerate triangle.
      if (r > 0) m.indices.insert(m.indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s)});
      if (r < rings - 1) m.indices.insert(m.indices.end(), {at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
    }
  return m;
}

// An n x n grid of unit squares in the plane y = 0: area n^2, an open border.
TestMesh grid(int n) {
  TestMesh m;
  for (int z = 0; z <= n; ++z)
    for (int x = 0; x <= n; ++x) m.positions.insert(m.positions.end(), {static_cast<float>(x), 0.0f, static_cast<float>(z)});
  const auto at = [&](int x, int z) { return static_cast<std::uint32_t>(z * (n + 1) + x); };
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) m.indices.insert(m.indices.end(), {at(x, z), at(x, z + 1), at(x + 1, z), at(x + 1, z), at(x, z + 1), at(x + 1, z + 1)});
  return m;
}

const MeshoptApi& api() {
  static const Result<const MeshoptApi*> a = meshopt_api();
  REQUIRE_MESSAGE(a, a.message());
  return **a;
}

}  // namespace

TEST_CASE("a fine sphere's levels halve its triangles and stay within their stated error of the sphere") {
  const TestMesh s = sphere(64, 128);
  const std::vector<LodLevel> levels = build_lod_levels(api(), s.positions, s.indices);
  REQUIRE(levels.size() >= 3);
  CHECK(levels[0].indices == s.indices);
  CHECK(levels[0].stats.error == 0.0f);
  // The worst distance from the unit sphere of any point of a level's triangles (corners, centroids
  // and edge midpoints): the full mesh's own chords sag inwards too, so a level's error is
  // measured against the full level's.
  const auto worst_distance = [&](const std::vector<std::uint32_t>& ix) {
    float worst = 0.0f;
    for (size_t t = 0; t < ix.size(); t += 3) {
      const glm::vec3 a = s.vertex(ix[t]), b = s.vertex(ix[t + 1]), c = s.vertex(ix[t + 2]);
      for (const glm::vec3& p : {a, b, c, (a + b + c) / 3.0f, (a + b) / 2.0f, (b + c) / 2.0f, (a + c) / 2.0f})
        worst = std::max(worst, std::abs(glm::length(p) - 1.0f));
    }
    return worst;
  };
  const float full_worst = worst_distance(s.indices);
  for (size_t l = 1; l < levels.size(); ++l) {
    CAPTURE(l);
    const std::vector<std::uint32_t>& ix = levels[l].indices;
    REQUIRE(ix.size() % 3 == 0);
    CHECK(4 * ix.size() <= 3 * levels[l - 1].indices.size());
    CHECK(levels[l].stats.error > levels[l - 1].stats.error);
    CHECK(levels[l].stats.error <= kLodMaxRelativeError * 2.0f + 1e-6f);  // the sphere's extent is 2
    // The same sphere in fewer triangles: each about twice as large (the surface barely shrinks).
    CHECK(levels[l].stats.triangle_area * static_cast<float>(levels[l].indices.size()) ==
          doctest::Approx(levels[0].stats.triangle_area * static_cast<float>(s.indices.size())).epsilon(0.02));
    for (std::uint32_t i : ix) REQUIRE(i < s.positions.size() / 3);
    const float worst = worst_distance(ix) - full_worst;
    INFO("level " << l << ": " << ix.size() / 3 << " triangles, stated error " << levels[l].stats.error << ", measured " << worst);
    CHECK(worst <= levels[l].stats.error);
  }
}

TEST_CASE("a flat grid simplifies to far fewer triangles with its area and border kept") {
  const TestMesh g = grid(32);
  const std::vector<LodLevel> levels = build_lod_levels(api(), g.positions, g.indices);
  REQUIRE(levels.size() >= 2);
  for (const LodLevel& level : levels) {
    double area = 0;
    for (size_t t = 0; t < level.indices.size(); t += 3) {
      const glm::vec3 a = g.vertex(level.indices[t]), b = g.vertex(level.indices[t + 1]), c = g.vertex(level.indices[t + 2]);
      const glm::vec3 n = glm::cross(b - a, c - a);
      CHECK(n.y >= 0.0f);  // the winding stays (the grid's triangles face +y)
      area += 0.5 * glm::length(n);
    }
    CHECK(area == doctest::Approx(32.0 * 32.0).epsilon(1e-5));
    CHECK(level.stats.error <= 1e-4f);
    CHECK(level.stats.triangle_area * static_cast<float>(level.indices.size() / 3) == doctest::Approx(32.0 * 32.0).epsilon(1e-5));
  }
  CHECK(levels.back().indices.size() * 8 <= g.indices.size());
}

TEST_CASE("small batches are kept as they are") {
  const TestMesh g = grid(4);  // 32 triangles, under kLodMinTriangles
  CHECK(build_lod_levels(api(), g.positions, g.indices).size() == 1);
  CHECK(build_lod_levels(api(), {}, {}).size() == 1);
}

TEST_CASE("the coarsest level within kLodMaxErrorPx and kLodMaxTrianglePixels is chosen") {
  // Errors 0.001, 0.004, 0.01; triangles of 1e-6, 2e-6, 4e-6 and 8e-6 square units.
  std::vector<LodStats> levels{{0.0f, 1e-6f}, {0.001f, 2e-6f}, {0.004f, 4e-6f}, {0.01f, 8e-6f}};
  const float p = kLodMaxErrorPx;
  CHECK(choose_lod_level(levels, 200.0f * p) == 2);  // errors 0.2, 0.8 and 2 times the bound
  CHECK(choose_lod_level(levels, 100.0f * p) == 3);  // the last exactly at it
  CHECK(choose_lod_level(levels, 2000.0f * p) == 0);
  CHECK(choose_lod_level(levels, 0.0f) == 3);
  CHECK(choose_lod_level(levels, INFINITY) == 0);
  CHECK(choose_lod_level(levels, NAN) == 0);
  CHECK(choose_lod_level({}, 10.0f) == 0);
  // Large triangles stop the coarsening first: at 100 px a unit, 8e-6 is 0.08 px^2, so make them big.
  for (LodStats& s : levels) s.triangle_area *= kLodMaxTrianglePixels / (4e-6f * 100.0f * p * 100.0f * p);
  CHECK(choose_lod_level(levels, 100.0f * p) == 2);  // level 3's triangles twice the bound
}

TEST_CASE("a meshoptimizer library that is missing or incomplete is refused in one line") {
  auto missing = load_meshopt({"libp2m_no_such_meshoptimizer.so"});
  REQUIRE_FALSE(missing);
  CHECK(missing.message().find("cannot load the meshoptimizer library libp2m_no_such_meshoptimizer.so") != std::string::npos);
  CHECK(missing.message().find("libmeshoptimizer2d") != std::string::npos);
  CHECK(missing.message().find('\n') == std::string::npos);
  auto wrong = load_meshopt({"libm.so.6"});
  REQUIRE_FALSE(wrong);
  CHECK(wrong.message().find("lacks entry points") != std::string::npos);
}

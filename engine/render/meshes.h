// Unit meshes the renderer instances: a sphere, an open tube along +Y from y=0 to y=1 (the
// vertex shader tapers and orients it per bone) and a disc in the XZ plane.
#pragma once

#include <cstdint>
#include <vector>

namespace p2m::render {

struct MeshData {
  std::vector<float> vertices;  // x y z nx ny nz per vertex
  std::vector<std::uint32_t> indices;  // triangles, counter-clockwise seen from outside
  int vertex_count() const { return static_cast<int>(vertices.size() / 6); }
};

MeshData unit_sphere(int rings, int segments);

// Joint spheres are tessellated by their size on screen. A polygon of S segments inscribed in a
// circle of r pixels strays from it by at most r (1 - cos(pi / S)); each level serves the radii
// for which that stays under kSphereTolerancePx, the last (10 x 16, what every sphere had
// before) all larger ones.
struct SphereLevel {
  int rings, segments;
};
inline constexpr SphereLevel kSphereLevels[] = {{5, 8}, {6, 10}, {8, 12}, {10, 16}};
inline constexpr int kSphereLevelCount = 4;
inline constexpr float kSphereTolerancePx = 1.0f / 3.0f;
// Index into kSphereLevels for a sphere of `radius_px` pixels on screen (huge: the finest).
int sphere_level(float radius_px);
// Bones likewise: a tube's silhouette is its two outer edges, within kSphereTolerancePx of the
// round tube's at `segments` around for radii up to where the next level takes over; the last
// level (14, what every tube had before) serves all larger ones. A thin tube's long slivers are
// what llvmpipe pays for in the skeleton passes.
inline constexpr int kTubeLevels[] = {8, 10, 14};
inline constexpr int kTubeLevelCount = 3;
// Index into kTubeLevels for a tube of `radius_px` pixels on screen (huge: the finest).
int tube_level(float radius_px);
MeshData unit_tube(int segments);
MeshData unit_disc(int segments);

}  // namespace p2m::render

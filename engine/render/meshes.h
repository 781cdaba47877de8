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
MeshData unit_tube(int segments);
MeshData unit_disc(int segments);

}  // namespace p2m::render

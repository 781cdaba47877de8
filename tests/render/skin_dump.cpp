// p2m_skin_dump FILE ANIMATION FRAME...: our CPU skinning of a glTF's mesh at frames of one of its
// animations (resampled at 30 fps), printed for tests/render/skinning_reference_test.py to
// compare with its own numpy skinning. Output: "frame F" then one "x y z" line per vertex,
// primitives in file order.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/gltf_mesh.h"
#include "engine/skinning.h"

int main(int argc, char** argv) {
  using namespace p2m::engine;
  if (argc < 4) return std::fprintf(stderr, "usage: p2m_skin_dump FILE ANIMATION FRAME...\n"), 2;
  auto asset = read_gltf_file(argv[1]);
  if (!asset) return std::fprintf(stderr, "p2m_skin_dump: %s\n", asset.message().c_str()), 1;
  auto mesh = read_gltf_mesh(argv[1]);
  if (!mesh) return std::fprintf(stderr, "p2m_skin_dump: %s\n", mesh.message().c_str()), 1;
  const Clip* clip = nullptr;
  for (const Clip& c : asset->animations)
    if (c.name == argv[2]) clip = &c;
  if (!clip) return std::fprintf(stderr, "p2m_skin_dump: no animation '%s'\n", argv[2]), 1;
  for (int i = 3; i < argc; ++i) {
    const int f = std::atoi(argv[i]);
    if (f < 0 || f >= clip->motion.frame_count()) return std::fprintf(stderr, "p2m_skin_dump: frame %d out of range\n", f), 1;
    std::printf("frame %d\n", f);
    for (const Vec3& p : skinned_positions(*mesh, asset->skeleton, clip->motion, f)) std::printf("%.9g %.9g %.9g\n", p.x, p.y, p.z);
  }
  return 0;
}

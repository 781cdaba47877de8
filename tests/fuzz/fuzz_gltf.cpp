// libFuzzer target for the glTF readers (skeleton + animations, and skinned meshes), from
// memory with small caps. Whatever is refused must be one printable line naming the source;
// whatever is accepted must hold together: a mesh binds to the skeleton, skins to finite points.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>

#include "engine/gltf_mesh.h"
#include "engine/gltf_reader.h"
#include "engine/skinning.h"
#include "engine/text_escape.h"

namespace {

[[noreturn]] void die(const char* what, const std::string& detail) {
  std::fprintf(stderr, "p2m_fuzz_gltf: %s: %s\n", what, detail.c_str());
  std::abort();
}

void check_message(const std::string& m, const std::string& name) {
  if (m.rfind(name, 0) != 0 || m.find('\n') != std::string::npos) die("badly formed message", m);
  if (!p2m::is_printable_utf8(m)) die("message carries raw bytes", m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace p2m::engine;
  GltfReadOptions caps;
  caps.max_file_bytes = 1u << 20;
  caps.sample_fps = 10;
  const std::span<const unsigned char> bytes(data, size);
  // The same bytes as JSON and as GLB: the name's extension picks the parser.
  for (const std::string name : {"fuzz.gltf", "fuzz.glb"}) {
    auto asset = read_gltf_bytes(bytes, name, caps);
    if (!asset) {
      check_message(asset.message(), name);
      continue;
    }
    for (const std::string& w : asset.warnings)
      if (!p2m::is_printable_utf8(w)) die("warning carries raw bytes", w);
    auto mesh = read_gltf_mesh_bytes(bytes, name, caps);
    if (!mesh) {
      check_message(mesh.message(), name);
      continue;
    }
    if (mesh->vertex_count() > 100000) continue;  // skinning time is not what is fuzzed
    if (!check_mesh_binding(*mesh, asset->skeleton, name)) die("mesh does not bind to its own skeleton", name);
    for (const Vec3& p : skinned_positions(*mesh, asset->skeleton, asset->rest_pose, 0))
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) die("skinned position not finite", name);
  }
  return 0;
}

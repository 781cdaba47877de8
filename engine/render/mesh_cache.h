// GL buffers and textures of skinned meshes, uploaded on first sight and kept while the mesh
// lives (the cache holds a weak reference, so a freed mesh whose address is reused is not
// mistaken for the old one). Owned by a Renderer; use with its context current.
#pragma once

#include <memory>
#include <vector>

#include "engine/gltf_mesh.h"

namespace p2m::render {

struct SkinnedPrimitiveGl {
  unsigned vao = 0;
  unsigned buffers[6] = {0, 0, 0, 0, 0, 0};  // positions, normals, uvs, joints, weights, indices
  int index_count = 0;
  int texture = -1;  // into SkinnedMeshGl::textures
  bool double_sided = false;
  float base_colour[4] = {1, 1, 1, 1};  // the factor in display (sRGB-like) values
};

struct SkinnedMeshGl {
  std::weak_ptr<const engine::SkinnedMesh> mesh;
  std::vector<SkinnedPrimitiveGl> primitives;
  std::vector<unsigned> textures;
};

class MeshCache {
 public:
  MeshCache() = default;
  MeshCache(const MeshCache&) = delete;
  MeshCache& operator=(const MeshCache&) = delete;
  ~MeshCache();
  // The GL objects of `mesh`, uploading it when new; drops meshes that have died.
  const SkinnedMeshGl& get(const std::shared_ptr<const engine::SkinnedMesh>& mesh);

 private:
  std::vector<SkinnedMeshGl> entries_;
};

}  // namespace p2m::render

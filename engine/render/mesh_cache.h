// GL buffers and textures of skinned meshes, uploaded on first sight and kept while the mesh
// lives (the cache holds a weak reference, so a freed mesh whose address is reused is not
// mistaken for the old one). Owned by a Renderer; use with its context current.
#pragma once

#include <memory>
#include <vector>

#include "engine/gltf_mesh.h"

namespace p2m::render {

// Consecutive primitives that share a texture and sidedness: one draw call. Their base colours
// travel per vertex, so a mesh of many plain materials (BrainStem: 59) is one draw.
struct MeshBatchGl {
  int first_index = 0;  // into the mesh's index buffer
  int index_count = 0;
  int texture = -1;     // into SkinnedMeshGl::textures
  bool double_sided = false;
};

struct SkinnedMeshGl {
  std::weak_ptr<const engine::SkinnedMesh> mesh;
  unsigned vao = 0;
  // positions, normals, uvs, joints, weights, base colours, indices: every primitive's, in order
  unsigned buffers[7] = {0, 0, 0, 0, 0, 0, 0};
  std::vector<MeshBatchGl> batches;  // in primitive order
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

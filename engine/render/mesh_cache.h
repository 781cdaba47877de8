// GL buffers and textures of skinned meshes, uploaded on first sight and kept while the mesh
// lives (the cache holds a weak reference, so a freed mesh whose address is reused is not
// mistaken for the old one). Owned by a Renderer; use with its context current.
#pragma once

#include <cstdint>
#include <future>
#include <memory>
#include <vector>

#include "engine/gltf_mesh.h"
#include "engine/render/mesh_lod.h"

namespace p2m::render {

// One level of detail of a batch (mesh_lod.h): a range of the mesh's index buffer.
struct MeshLodGl {
  int first_index = 0;
  int index_count = 0;
};

// Consecutive primitives that share a texture and sidedness: one draw call. Their base colours
// travel per vertex, so a mesh of many plain materials (BrainStem: 59) is one draw.
struct MeshBatchGl {
  std::vector<MeshLodGl> levels;  // [0]: every triangle; then coarser
  std::vector<LodStats> stats;    // per level, for choose_lod_level
  int texture = -1;               // into SkinnedMeshGl::textures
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

// A mesh's levels of detail built on a worker, from copies (the mesh may die meanwhile): its positions, its
// index buffer as uploaded and its batches, which come back with their levels and the longer buffer.
struct MeshLevelJob {
  std::vector<float> positions;
  std::vector<std::uint32_t> indices;
  std::vector<MeshBatchGl> batches;
};

class MeshCache {
 public:
  MeshCache() = default;
  MeshCache(const MeshCache&) = delete;
  MeshCache& operator=(const MeshCache&) = delete;
  ~MeshCache();
  // The GL objects of `mesh`, uploading it when new (with levels of detail built by `meshopt` when
  // set_lod gave one before); drops meshes that have died. With asynchronous levels, a new mesh is
  // uploaded at its full triangles at once and its levels are added by the first call after a worker
  // thread has built them.
  const SkinnedMeshGl& get(const std::shared_ptr<const engine::SkinnedMesh>& mesh);
  void set_lod(const MeshoptApi* meshopt) { meshopt_ = meshopt; }
  // Levels built off the GL thread (the studio: a dense mesh costs ~50 ms of simplification, one
  // late frame), or in get() itself (the default: a frame drawn offscreen uses them at once).
  void set_async_lod(bool async) { async_lod_ = async; }
  // Meshes whose levels are still being built.
  int lods_pending() const { return static_cast<int>(pending_.size()); }
  // Forgets every entry without deleting its GL objects (Renderer::abandon_gl_objects).
  void abandon() {
    entries_.clear();
    pending_.clear();
  }

 private:
  struct PendingLevels {
    std::weak_ptr<const engine::SkinnedMesh> mesh;
    std::future<MeshLevelJob> levels;
  };
  void add_ready_levels();

  std::vector<SkinnedMeshGl> entries_;
  std::vector<PendingLevels> pending_;
  const MeshoptApi* meshopt_ = nullptr;  // null: every batch at its full triangles only
  bool async_lod_ = false;
};

}  // namespace p2m::render

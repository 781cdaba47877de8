// Uploading a SkinnedMesh: every primitive's vertices and indices appended into one set of
// attribute buffers (locations 0-5 of shaders/skinned.vert) under one VAO, draw batches over
// runs of primitives with their levels of detail after the full triangles in the index buffer,
// one mipmapped texture per decoded image.
#include "engine/render/mesh_cache.h"

#include <glad/gl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace p2m::render {

namespace {

void destroy(SkinnedMeshGl& m) {
  glDeleteBuffers(7, m.buffers);
  glDeleteVertexArrays(1, &m.vao);
  if (!m.textures.empty()) glDeleteTextures(static_cast<GLsizei>(m.textures.size()), m.textures.data());
  m.vao = 0;
  m.batches.clear();
  m.textures.clear();
}

template <class T>
void upload(GLenum target, unsigned buffer, const std::vector<T>& data) {
  glBindBuffer(target, buffer);
  glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), GL_STATIC_DRAW);
}

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Each batch's coarser levels (mesh_lod.h) appended to `indices` and listed in the batch, which holds its
// full triangles. Reads and writes only its arguments: for asynchronous levels it runs on a worker.
void add_levels(const MeshoptApi& meshopt, const std::vector<float>& positions, std::vector<MeshBatchGl>& batches,
                std::vector<std::uint32_t>& indices) {
  for (MeshBatchGl& b : batches) {
    const MeshLodGl full = b.levels[0];
    const std::vector<LodLevel> levels = build_lod_levels(
        meshopt, positions, std::span<const std::uint32_t>(indices).subspan(static_cast<size_t>(full.first_index), static_cast<size_t>(full.index_count)));
    b.stats = {levels[0].stats};
    for (size_t l = 1; l < levels.size(); ++l) {
      b.levels.push_back({static_cast<int>(indices.size()), static_cast<int>(levels[l].indices.size())});
      b.stats.push_back(levels[l].stats);
      append(indices, levels[l].indices);
    }
  }
}

// The mesh uploaded. With `levels_later` (and meshopt) the batches get their full triangles only, and
// the job to build the rest is written there; otherwise the levels are built and uploaded here.
SkinnedMeshGl make(const std::shared_ptr<const engine::SkinnedMesh>& mesh, const MeshoptApi* meshopt, MeshLevelJob* levels_later) {
  SkinnedMeshGl g;
  g.mesh = mesh;
  for (const engine::MeshTexture& t : mesh->textures) {
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Row 0 of the image is glTF's v = 0, which is where GL puts the first row: no flip.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, t.width, t.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    g.textures.push_back(tex);
  }
  glBindTexture(GL_TEXTURE_2D, 0);

  std::vector<float> positions, normals, uvs, weights, colours;
  std::vector<std::uint16_t> joints;
  std::vector<std::uint32_t> indices;
  for (const engine::MeshPrimitive& p : mesh->primitives) {
    const auto base = static_cast<std::uint32_t>(positions.size() / 3);
    const size_t n = static_cast<size_t>(p.vertex_count());
    append(positions, p.positions);
    append(normals, p.normals);
    if (p.uvs.empty()) uvs.resize(uvs.size() + 2 * n, 0.0f);  // never sampled: such a batch is untextured
    else append(uvs, p.uvs);
    append(joints, p.joints);
    append(weights, p.weights);
    // The factor is linear; the texture and everything else here are display values.
    std::array<float, 4> colour{};
    for (int c = 0; c < 3; ++c) colour[static_cast<size_t>(c)] = std::pow(p.base_colour[static_cast<size_t>(c)], 1.0f / 2.2f);
    colour[3] = p.base_colour[3];
    for (size_t v = 0; v < n; ++v) colours.insert(colours.end(), colour.begin(), colour.end());
    const int texture = p.uvs.empty() ? -1 : p.texture;
    const int first = static_cast<int>(indices.size());
    for (std::uint32_t i : p.indices) indices.push_back(base + i);
    const int count = static_cast<int>(p.indices.size());
    if (!g.batches.empty() && g.batches.back().texture == texture && g.batches.back().double_sided == p.double_sided)
      g.batches.back().levels[0].index_count += count;
    else
      g.batches.push_back({{{first, count}}, {}, texture, p.double_sided});
  }
  for (MeshBatchGl& b : g.batches) b.stats.push_back({});
  if (meshopt && levels_later) *levels_later = {positions, indices, g.batches};
  else if (meshopt) add_levels(*meshopt, positions, g.batches, indices);

  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(7, g.buffers);
  // Attribute i (skinned.vert's locations) from buffer i; the joints stay integers.
  const auto attribute = [&](GLuint i, const auto& values, GLint size) {
    upload(GL_ARRAY_BUFFER, g.buffers[i], values);
    glEnableVertexAttribArray(i);
    if constexpr (std::is_same_v<std::decay_t<decltype(values[0])>, float>)
      glVertexAttribPointer(i, size, GL_FLOAT, GL_FALSE, 0, nullptr);
    else
      glVertexAttribIPointer(i, size, GL_UNSIGNED_SHORT, 0, nullptr);
  };
  attribute(0, positions, 3);
  attribute(1, normals, 3);
  attribute(2, uvs, 2);
  attribute(3, joints, 4);
  attribute(4, weights, 4);
  attribute(5, colours, 4);
  upload(GL_ELEMENT_ARRAY_BUFFER, g.buffers[6], indices);
  glBindVertexArray(0);
  return g;
}

}  // namespace

MeshCache::~MeshCache() {
  for (SkinnedMeshGl& m : entries_) destroy(m);
}

void MeshCache::add_ready_levels() {
  for (auto p = pending_.begin(); p != pending_.end();) {
    if (p->levels.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      ++p;
      continue;
    }
    MeshLevelJob done = p->levels.get();
    const std::shared_ptr<const engine::SkinnedMesh> alive = p->mesh.lock();
    for (SkinnedMeshGl& m : entries_) {
      if (!alive || m.mesh.lock() != alive) continue;
      m.batches = std::move(done.batches);
      // The element buffer is the VAO's: bind it to replace the indices with the longer list.
      glBindVertexArray(m.vao);
      upload(GL_ELEMENT_ARRAY_BUFFER, m.buffers[6], done.indices);
      glBindVertexArray(0);
    }
    p = pending_.erase(p);
  }
}

const SkinnedMeshGl& MeshCache::get(const std::shared_ptr<const engine::SkinnedMesh>& mesh) {
  for (SkinnedMeshGl& m : entries_)
    if (m.mesh.expired()) destroy(m);
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](const SkinnedMeshGl& m) { return m.mesh.expired(); }), entries_.end());
  if (!pending_.empty()) add_ready_levels();
  for (const SkinnedMeshGl& m : entries_)
    if (m.mesh.lock() == mesh) return m;
  if (!async_lod_ || !meshopt_) {
    entries_.push_back(make(mesh, meshopt_, nullptr));
    return entries_.back();
  }
  MeshLevelJob job;
  entries_.push_back(make(mesh, meshopt_, &job));
  const MeshoptApi* meshopt = meshopt_;
  pending_.push_back({mesh, std::async(std::launch::async, [meshopt, job = std::move(job)]() mutable {
                        add_levels(*meshopt, job.positions, job.batches, job.indices);
                        return std::move(job);
                      })});
  return entries_.back();
}

}  // namespace p2m::render

// Uploading a SkinnedMesh: one VAO per primitive with separate attribute buffers (locations 0-4
// of shaders/skinned.vert), one mipmapped texture per decoded image.
#include "engine/render/mesh_cache.h"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>

namespace p2m::render {

namespace {

void destroy(SkinnedMeshGl& m) {
  for (SkinnedPrimitiveGl& p : m.primitives) {
    glDeleteBuffers(6, p.buffers);
    glDeleteVertexArrays(1, &p.vao);
  }
  if (!m.textures.empty()) glDeleteTextures(static_cast<GLsizei>(m.textures.size()), m.textures.data());
  m.primitives.clear();
  m.textures.clear();
}

template <class T>
void upload(GLenum target, unsigned buffer, const std::vector<T>& data) {
  glBindBuffer(target, buffer);
  glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), GL_STATIC_DRAW);
}

SkinnedMeshGl make(const std::shared_ptr<const engine::SkinnedMesh>& mesh) {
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
  for (const engine::MeshPrimitive& p : mesh->primitives) {
    SkinnedPrimitiveGl pg;
    glGenVertexArrays(1, &pg.vao);
    glBindVertexArray(pg.vao);
    glGenBuffers(6, pg.buffers);
    upload(GL_ARRAY_BUFFER, pg.buffers[0], p.positions);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    upload(GL_ARRAY_BUFFER, pg.buffers[1], p.normals);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    if (!p.uvs.empty()) {
      upload(GL_ARRAY_BUFFER, pg.buffers[2], p.uvs);
      glEnableVertexAttribArray(2);
      glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    }
    upload(GL_ARRAY_BUFFER, pg.buffers[3], p.joints);
    glEnableVertexAttribArray(3);
    glVertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, 0, nullptr);
    upload(GL_ARRAY_BUFFER, pg.buffers[4], p.weights);
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    upload(GL_ELEMENT_ARRAY_BUFFER, pg.buffers[5], p.indices);
    glBindVertexArray(0);
    pg.index_count = static_cast<int>(p.indices.size());
    pg.texture = p.uvs.empty() ? -1 : p.texture;
    pg.double_sided = p.double_sided;
    // The factor is linear; the texture and everything else here are display values.
    for (int c = 0; c < 3; ++c) pg.base_colour[c] = std::pow(p.base_colour[static_cast<size_t>(c)], 1.0f / 2.2f);
    pg.base_colour[3] = p.base_colour[3];
    g.primitives.push_back(pg);
  }
  return g;
}

}  // namespace

MeshCache::~MeshCache() {
  for (SkinnedMeshGl& m : entries_) destroy(m);
}

const SkinnedMeshGl& MeshCache::get(const std::shared_ptr<const engine::SkinnedMesh>& mesh) {
  for (SkinnedMeshGl& m : entries_)
    if (m.mesh.expired()) destroy(m);
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](const SkinnedMeshGl& m) { return m.mesh.expired(); }), entries_.end());
  for (const SkinnedMeshGl& m : entries_)
    if (m.mesh.lock() == mesh) return m;
  entries_.push_back(make(mesh));
  return entries_.back();
}

}  // namespace p2m::render

// Skinned meshes of a glTF/GLB: the primitives of every node skinned by the skeleton's skin,
// validated once here (accessor ranges and lengths, joint indices, weights, inverse bind
// matrices) and bound to the skeleton that read_gltf_file makes of the same skin.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/gltf_reader.h"
#include "engine/math.h"
#include "engine/status.h"

namespace p2m::engine {

// x -> linear * x + translation.
struct AffineMap {
  Mat3 linear;
  Vec3 translation;
  Vec3 apply(Vec3 x) const { return linear * x + translation; }
};
AffineMap operator*(const AffineMap& a, const AffineMap& b);

struct MeshTexture {  // decoded base colour texture, top row first, RGBA8 (sRGB values)
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;
};

constexpr int kMaxInfluences = 4;  // per vertex, what the GPU path and the CPU skinning use

struct MeshPrimitive {
  std::string name;                      // "mesh 0 'fox1' primitive 0", for messages
  std::vector<float> positions;          // 3 per vertex, the mesh's bind space (file units)
  std::vector<float> normals;            // 3 per vertex; from the triangles when the file has none
  std::vector<float> uvs;                // 2 per vertex, or empty
  std::vector<std::uint16_t> joints;     // kMaxInfluences per vertex: skeleton joint indices
  std::vector<float> weights;            // kMaxInfluences per vertex, summing to 1, largest first
  std::vector<std::uint32_t> indices;    // triangles
  std::array<float, 4> base_colour{1, 1, 1, 1};  // the material's factor (linear RGBA)
  int texture = -1;                      // into SkinnedMesh::textures, sampled at uvs
  bool double_sided = false;
  int vertex_count() const { return static_cast<int>(positions.size() / 3); }
};

struct SkinnedMesh {
  std::string source;
  std::vector<std::string> joint_names;  // the skeleton it binds to, in skeleton order
  // Per skeleton joint: bind space -> that joint's frame as our forward kinematics sees it
  // (glTF's inverse bind matrix, with the scale our scale-free skeleton leaves out put back).
  // A vertex's skinned position at a pose is sum_i w_i * world(j_i) * bind[j_i] * x.
  std::vector<AffineMap> bind;
  std::vector<MeshPrimitive> primitives;
  std::vector<MeshTexture> textures;
  int vertex_count() const;
};

// Meshes of the nodes that use skin `options.skin`. Errors name the file, mesh, primitive and
// accessor; recoverable oddities (more than four influences, weights not summing to one, no
// weights at all, unsupported primitive modes, undecodable textures) are warnings.
Result<SkinnedMesh> read_gltf_mesh(const std::string& path, const GltfReadOptions& options = {});
// The same from memory; external images and buffers are not read.
Result<SkinnedMesh> read_gltf_mesh_bytes(std::span<const unsigned char> bytes, const std::string& name,
                                         const GltfReadOptions& options = {});

}  // namespace p2m::engine

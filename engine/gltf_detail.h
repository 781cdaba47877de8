// Internals shared by the glTF readers (skeleton and animations: gltf_reader.cpp; meshes:
// gltf_mesh.cpp): the checked tinygltf load, bounds-checked accessor decoding, node transforms
// and the skin -> skeleton mapping. Not an API: only engine/gltf_*.cpp include it.
#pragma once

// Keep these macros identical to engine/tinygltf_impl.cpp (they change tinygltf's class defaults).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/gltf_reader.h"
#include "engine/math.h"
#include "engine/status.h"

namespace p2m::engine::gltf_detail {

std::string str(std::uint64_t v);
std::string str(int v);
std::string str(double v);

// Failure carrying the project's one-line message for `file`; quoted file content is escaped.
struct Fail {
  const std::string& file;
  Status operator()(const std::string& what, const std::string& expected = {}, const std::string& found = {}) const;
};

// The file (or, when `bytes` is given, those bytes under the name `path`) checked for size and
// GLB consistency, then parsed by tinygltf. `keep_images`: encoded bytes of data-URI images are
// kept in Image::image (bufferView images are read from their view, external ones by the
// caller); otherwise images are skipped. From memory, external buffers are refused.
Result<tinygltf::Model> load_model(const std::string& path, const std::span<const unsigned char>* bytes,
                                   const GltfReadOptions& options, bool keep_images, std::vector<std::string>* warnings);

struct Decoded {
  std::vector<double> values;  // count x components
  int components = 0;
  std::size_t count = 0;
};

// Decodes accessor `index` (expected `type`, component types from `allowed`) into doubles, every
// byte range checked. Integer components are decoded as normalized when the accessor says so
// or `force_normalized`. `what` names the use in messages ("mesh 0 primitive 1 POSITION").
Result<Decoded> decode_accessor(const tinygltf::Model& m, int index, int type, const std::vector<int>& allowed,
                                bool force_normalized, const std::string& what, const Fail& fail);

// The bytes `[offset, offset + length)` of buffer view `view_index`, checked.
Result<std::span<const unsigned char>> view_bytes(const tinygltf::Model& m, int view_index, const std::string& what,
                                                  const Fail& fail);

// glTF composes T * R * S per node.
struct Trs {
  Vec3 t;
  Quat r;
  Vec3 s{1, 1, 1};
};

struct Affine {
  Mat3 linear;
  Vec3 translation;
};
Affine operator*(const Affine& a, const Affine& b);
Affine to_affine(const Trs& x);

// One skeleton joint: which node it is, and the non-joint nodes folded into it.
struct JointMap {
  int node = -1;      // -1: the synthetic root
  int parent = -1;    // skeleton index
  std::vector<int> between;  // non-joint nodes from the parent joint (or scene root) down to this node
};

struct Mapping {
  std::vector<JointMap> joints;
  std::vector<int> joint_of_node;      // node -> skeleton index or -1
  std::vector<bool> folded_node;       // node is a non-joint folded into some joint (animated like a joint)
  std::vector<Trs> rest;               // node -> rest TRS
  std::vector<int> node_parent;        // node -> parent node or -1 (checked: a forest)
  std::vector<std::string> names;
};

// The skeleton's local pose (translations and rotations per joint) from per-node TRS; uniform
// scale accumulates in `accumulated_scale` (per joint) and is baked into translations.
void evaluate_pose(const Mapping& map, const std::vector<Trs>& node_trs, Vec3* translations, Quat* rotations,
                   std::vector<double>& accumulated_scale, bool* lost_scale);

// Validates the node hierarchy and maps skin `options.skin` onto skeleton joints.
Result<Mapping> map_skin(const tinygltf::Model& m, const GltfReadOptions& options, const std::string& file,
                         std::vector<std::string>* warnings);

}  // namespace p2m::engine::gltf_detail

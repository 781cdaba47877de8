// Internal to the glTF writer (engine/gltf_writer.cpp, engine/gltf_proxy.cpp): affine node
// transforms, typed data appended to a tinygltf model, a clip's animation on joint nodes, and the
// final serialisation. Not a public header: it exposes tinygltf types.
#pragma once
// Keep these macros identical to engine/tinygltf_impl.cpp (they change tinygltf's class defaults).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "engine/math.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::engine::gltf_build {

// x' = linear * x + translation; glTF's T * R * S, or a node's matrix.
struct Affine {
  Mat3 linear;
  Vec3 translation;
};
Affine operator*(const Affine& a, const Affine& b);
Affine inverse(const Affine& a);                  // a must be invertible (checked by the caller's asset)
Affine node_affine(const tinygltf::Node& node);   // the node's own TRS or matrix

// Diagonal of the rest pose's bounding box (at least 1e-9): the yardstick for "moves" and "same".
double rest_extent(const Skeleton& skeleton);

// Appends `bytes` to buffer 0 (created if absent), 4-byte aligned, as a new bufferView.
int add_view(tinygltf::Model* model, const void* bytes, size_t size, int target = 0);
// A FLOAT accessor over `values` (count x components); min/max when `bounds`.
int add_float_accessor(tinygltf::Model* model, const std::vector<float>& values, int type, bool bounds, int target = 0);

// One node's keys, one per frame: rotations always, translations when not empty, and a constant
// scale when `hold_scale` (its rest scale, for tools that keep a previous animation's values).
struct NodeTrack {
  int node = -1;
  std::vector<Quat> rotations;
  std::vector<Vec3> translations;
  bool hold_scale = false;
  Vec3 scale{1, 1, 1};
};
// Adds a LINEAR animation with one shared time input (min/max set); quaternions are normalized and
// kept in one hemisphere from key to key, so interpolation takes the short way.
void add_animation(tinygltf::Model* model, const std::string& name, double frame_time_s, int frames,
                   const std::vector<NodeTrack>& tracks);

// Serialises `model` as GLB (path ends .glb) or glTF JSON with an embedded buffer (.gltf), through
// a temporary file renamed into place.
Status write_model(const std::string& path, const tinygltf::Model& model);
// True for .glb / .gltf (any case).
bool is_gltf_path(const std::string& path);

}  // namespace p2m::engine::gltf_build

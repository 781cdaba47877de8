// glTF 2.0 / GLB writer: a clip as a named animation, either added to the glTF asset its skeleton
// came from (meshes, skins, materials, textures, other nodes and extensions kept), or, for a
// skeleton without an asset (BVH), on a generated character: the joints as nodes and a proxy mesh
// with one tapered shape per bone, rigidly skinned to it.
#pragma once

#include <string>

#include "engine/clip.h"
#include "engine/status.h"

namespace p2m::engine {

struct GltfWriteOptions {
  std::string animation_name;       // empty: the clip's name
  bool replace_animations = false;  // asset: drop its own animations instead of keeping them
};

// What is written, in both cases:
// - Every joint node gets a LINEAR rotation channel (unit quaternions, one hemisphere from key to
//   key); a translation channel only where the translation leaves the node's rest value (the root)
//   or where an animation kept in the asset animates it, and a constant rest scale only where a kept
//   animation animates scale: Blender and engines keep the previous animation's value of a channel
//   the next one does not key. One shared time input with min/max.
// - The animation's name is made unique among the animations kept (" 2", " 3", ... appended).
// - Output by extension: .glb (one BIN chunk) or .gltf (JSON, buffer as a data URI, images
//   embedded); through a temporary file renamed into place.
//
// `asset_path` must be the glTF/GLB whose skin (`skin`) gave `clip.skeleton`: the same joints,
// parents and rest pose as engine/gltf_reader reads them, else an error naming both. The clip's
// joint transforms are turned back into node TRS through the asset's own node hierarchy (non-joint
// nodes between joints stay at rest), so the asset shows the clip's world pose of every joint.
// External buffers and images are embedded; the asset's animations are kept unless replaced.
Status write_gltf_on_asset(const std::string& out_path, const std::string& asset_path, const Clip& clip,
                           const GltfWriteOptions& options = {}, int skin = 0);

// A new character for a skeleton without a mesh.
Status write_gltf_proxy(const std::string& out_path, const Clip& clip, const GltfWriteOptions& options = {});

}  // namespace p2m::engine

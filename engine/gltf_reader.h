// glTF 2.0 / GLB reader: one skin's joints become a Skeleton, its rest pose a one-frame Motion,
// and every animation a Clip resampled at a fixed rate. Sizes are checked before tinygltf parses.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "engine/clip.h"
#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::engine {

struct GltfReadOptions {
  std::size_t max_file_bytes = 256u << 20;  // the file, and each external buffer it names
  double sample_fps = 30.0;                 // animations are resampled at this rate
  int skin = 0;                             // which skin gives the skeleton
};

// How the glTF scene maps onto our scale-free skeleton:
// - Joints are the skin's joint nodes, parents first (depth-first in glTF child order). A joint's
//   parent is its nearest ancestor that is also a joint; transforms of non-joint nodes in between
//   (and above the root: e.g. CesiumMan's Z_UP and Armature) are folded into the child joint's
//   local transform, so world positions equal the glTF's; their animation channels apply too.
// - A skin with several roots gets a synthetic root "skin_root" at the origin (identity) and each
//   former root carries its full world transform.
// - Scale: uniform scale is baked into descendants' translations (FK without scale reproduces the
//   world positions); non-uniform scale is approximated by its geometric mean, with a warning.
// - Unnamed joints are named "joint_<node index>"; duplicate names get "_2", "_3", ... suffixes.
struct GltfAsset {
  Skeleton skeleton;             // the skin's joints, parents before children
  Motion rest_pose;              // one frame: node TRS of the joints
  std::vector<Clip> animations;  // each animation resampled at sample_fps, on `skeleton`
  std::vector<int> joint_nodes;  // per skeleton joint: its glTF node (-1: the synthetic root)
};

// Errors are one line naming the element: `file: what; expected X, found Y`.
// Recoverable oddities (non-uniform scale, animated non-joint nodes, ...) go to warnings.
// Messages and warnings never carry raw bytes of the file (escape_for_message).
Result<GltfAsset> read_gltf_file(const std::string& path, const GltfReadOptions& options = {});
// The same from memory (fuzzing, tests); `name` stands for the path in messages and decides
// .gltf/.glb with the magic. External buffers are refused.
Result<GltfAsset> read_gltf_bytes(std::span<const unsigned char> bytes, const std::string& name,
                                  const GltfReadOptions& options = {});

}  // namespace p2m::engine

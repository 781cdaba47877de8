// BVH reader: a tolerant parser for Biovision hierarchy files as they exist in the wild,
// with strict validation that reports every failure as `file:line: what; expected X, found Y`.
#pragma once

#include <atomic>
#include <cstddef>
#include <string>
#include <string_view>

#include "engine/clip.h"
#include "engine/status.h"

namespace p2m::engine {

struct BvhReadOptions {
  std::size_t max_file_bytes = 256u << 20;
  int max_joints = kMaxJoints;  // every skeleton joint, End Sites included
  int max_frames = kMaxFrames;
  // frames x joints: bounds the memory of the decoded motion (56 bytes a sample), which a
  // small file could otherwise inflate (many channel-less joints, many short rows).
  std::size_t max_samples = std::size_t{1} << 25;
  // When set, the fraction of frame rows read so far (0..1), for a progress bar on another thread.
  std::atomic<float>* progress = nullptr;
};

// Parses BVH text; `source` names the file in messages.
//
// Conventions of the resulting Clip:
// - Joints in file (pre-)order, so parents come before children. An `End Site` becomes a leaf
//   joint flagged end_site, named "<parent>_End" (made unique with a number if needed).
// - Every joint's local translation is its OFFSET, except that position channels REPLACE the
//   offset components they name (Xposition replaces x, ...). This is what Blender and most
//   tools do for the root, and it is applied the same way to any joint with position channels.
// - The local rotation composes the rotation channels in file order, R = R_first * R_second *
//   R_third (intrinsic; math.h from_euler_deg with the joint's order); a joint with fewer than
//   three rotation channels composes the ones it has.
// - Keywords are accepted in any case; a joint name is the rest of its ROOT/JOINT line, trimmed.
// - `Frames: 0` yields the rest pose as a single frame, with a warning.
Result<Clip> parse_bvh(std::string_view text, const std::string& source, const BvhReadOptions& options = {});

// Checks the file size BEFORE reading it all, then parses.
Result<Clip> read_bvh_file(const std::string& path, const BvhReadOptions& options = {});

}  // namespace p2m::engine

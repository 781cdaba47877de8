// Writing a motion of a reduced skeleton back on the creature's original skeleton, so a retargeted clip
// plays on the target's own joints and rest offsets (dropped joints at rest).
#pragma once

#include "engine/motion.h"
#include "engine/skeleton.h"
#include "retarget/pairing.h"

namespace p2m::retarget {

// Kept joints take the reduced joints' world rotations, the reduced root also its world position;
// dropped joints and the joints above the reduced root keep their rest rotation and offset, except
// the file's root: it carries the travel, and when it stands on the ground under the body (a glTF
// armature node) it stays there, turned with the body's heading (retarget_clip.cpp).
engine::Motion expand_to_original(const ReducedSkeleton& reduced, const engine::Skeleton& original,
                                  const engine::Motion& motion);

// The joint of the original skeleton whose translation carries the body in what expand_to_original
// writes: the file's root, or the reduced root when the file's root stands on the ground under it.
int body_joint(const ReducedSkeleton& reduced, const engine::Skeleton& original);

}  // namespace p2m::retarget

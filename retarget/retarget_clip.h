// Writing a motion of a reduced skeleton back on the creature's original skeleton, so a retargeted clip
// plays on the target's own joints and rest offsets (dropped joints at rest).
#pragma once

#include "engine/motion.h"
#include "engine/skeleton.h"
#include "retarget/pairing.h"

namespace p2m::retarget {

// Kept joints take the reduced joints' world rotations, the reduced root also its world position;
// dropped joints and the joints above the reduced root keep their rest rotation and offset.
engine::Motion expand_to_original(const ReducedSkeleton& reduced, const engine::Skeleton& original,
                                  const engine::Motion& motion);

}  // namespace p2m::retarget

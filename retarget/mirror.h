// Left/right mirroring of a side's motions, the training data's second augmentation beside the
// heading turn (docs/method.md §4): a dog that leads with its left fore in every clip also teaches
// the networks the gait that leads with the right. The mirror of a pose reflects the world across a
// vertical plane and swaps each left chain with its right partner; on a skeleton whose rest offsets
// are symmetric this is again a pose of the same skeleton with the same bone lengths.
#pragma once

#include <optional>
#include <vector>

#include "engine/math.h"
#include "engine/motion.h"
#include "retarget/pairing.h"

namespace p2m::retarget {

struct MirrorMap {
  std::vector<int> partner;  // reduced joint -> its mirror image (itself on the spine, head and tail)
  engine::Vec3 lateral;      // unit axis the rest offsets are symmetric about, in the joints' local frame
};

// The share of the side's height H by which a joint's mirrored rest offset may miss its partner's.
inline constexpr double kMirrorTolerance = 0.02;

// The side's mirror, or none when it has no left/right limb pairs of equal length or its rest
// offsets are not symmetric within kMirrorTolerance * H (then mirroring would change bone lengths).
std::optional<MirrorMap> mirror_map(const SidePairing& side);

// `motion` (on the side's reduced skeleton, canonical Y-up) mirrored across the world's X = 0
// plane. Reflections act on the root as R' = M_world R M_local and on every other joint as
// R' = M_local R M_local, so that each stays a rotation; translations are reflected with their frame.
engine::Motion mirror_motion(const engine::Skeleton& reduced, const MirrorMap& map, const engine::Motion& motion);

}  // namespace p2m::retarget

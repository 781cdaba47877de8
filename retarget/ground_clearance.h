// Ground clearance: a cleanup after the foot lock for the joints it does not hold. A tail, a head or a
// trunk that dips below the ground (the Fox's tail was more than 0.02 H under it in 71 % of the frames of
// a cleaned D1_004 retarget while its feet never were) is lifted by turning the joint it hangs from, up
// just far enough, bone lengths kept. The legs, their feet and everything carrying a foot stay as they are.
#pragma once

#include <vector>

#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"
#include "engine/up_axis.h"

namespace p2m::retarget {

struct GroundClearanceInput {
  const engine::Skeleton* skeleton = nullptr;  // the target's file skeleton
  const engine::Motion* motion = nullptr;
  std::vector<int> feet;  // the joints the foot lock holds; they, their ancestors and their descendants never turn
  engine::UpAxis up = engine::UpAxis::Y;
  double ground_height = 0;  // what joints are kept above (Model::target_floor), along `up`, file units
  // Sizes, indices, finite numbers.
  Status validate() const;
};

// Per joint, 1 when its rotation may turn to lift what hangs from it: not the file's root, not a foot, not
// an ancestor or a descendant of one.
std::vector<unsigned char> turnable_joints(const engine::Skeleton& skeleton, const std::vector<int>& feet);

// Every joint hanging from a turnable joint ends at or above the ground: frame by frame, parents first, a
// joint below it turns its parent by the smallest rotation that brings it to ground height (its bone keeps
// its length and its heading along the ground; a bone too short to reach is turned straight up). A frame
// with nothing below the ground is returned unchanged, so the correction starts and ends at zero.
Result<engine::Motion> clear_ground(const GroundClearanceInput& input);

}  // namespace p2m::retarget

// The foot lock applied to a model's retarget: the target's feet take the contact labels of the source
// feet they are paired with (by role), measured on the input at the model's rate, and are pinned on the
// ground the target's own poses stand on. This is the one place retarget, eval and the studio call it.
#pragma once

#include <vector>

#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"
#include "retarget/foot_lock.h"
#include "retarget/pairing.h"

namespace p2m::retarget {

// foot_lock's feet on the target's ORIGINAL skeleton: foot k is pairing.target.feet[k] (mapped through
// reduced.original_of) with source foot k's labels (`source_labels[frame * feet + k]`, as
// engine::foot_contacts returns them), its leg from the top of its role's chain and soles[k] (empty: 0).
std::vector<FootLockFoot> paired_feet(const Pairing& pairing, const std::vector<unsigned char>& source_labels,
                                      int frames, const std::vector<double>& soles = {});

// Where the target stands, file units along its up axis: its ground (ModelFile::target_ground), its floor
// (Model::target_floor) and how far above the ground each foot is planted (Model::target_soles, in
// pairing.target.feet order; empty: all 0).
struct TargetGround {
  double ground = 0;
  double floor = 0;
  std::vector<double> soles;
};

// The cleaned motion of a retarget. `source_reduced` is the input on the source's reduced skeleton at
// `fps` (RetargetDetail::source_reduced), frame for frame with `target_motion`, the output on the
// target's original skeleton; the source's labels use `contact_epsilon` (docs/method.md §5).
Result<engine::Motion> lock_retargeted_feet(const Pairing& pairing, const engine::Motion& source_reduced, double fps,
                                            double contact_epsilon, const engine::Skeleton& target_skeleton,
                                            const engine::Motion& target_motion, const TargetGround& ground,
                                            const FootLockOptions& options = {});

}  // namespace p2m::retarget

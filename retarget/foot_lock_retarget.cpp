// Wiring the foot lock to a pairing: labels from the source, feet and legs on the target's own skeleton.
#include "retarget/foot_lock_retarget.h"

#include "engine/analysis.h"
#include "retarget/retarget_clip.h"

namespace p2m::retarget {

std::vector<FootLockFoot> paired_feet(const Pairing& pairing, const std::vector<unsigned char>& labels, int frames,
                                      const std::vector<double>& soles) {
  const SidePairing& t = pairing.target;
  const size_t n = t.feet.size();
  std::vector<FootLockFoot> feet(n);
  for (size_t k = 0; k < n; ++k) {
    FootLockFoot& f = feet[k];
    f.joint = t.reduced.original_of[t.feet[k]];
    f.sole = k < soles.size() ? soles[k] : 0.0;
    // The leg starts at the top of its role's chain; a chain hanging straight from the reduced root
    // starts below it, so IK never turns the root (which carries the whole body).
    for (const RoleChain& c : t.chains)
      if (k < pairing.foot_roles.size() && c.role == pairing.foot_roles[k] && !c.joints.empty() && c.joints.front() != 0)
        f.limb_root = t.reduced.original_of[c.joints.front()];
    f.contact.assign(static_cast<size_t>(frames), 0);
    for (int fr = 0; fr < frames; ++fr) {
      const size_t i = static_cast<size_t>(fr) * n + k;
      if (i < labels.size()) f.contact[fr] = labels[i];
    }
  }
  return feet;
}

Result<engine::Motion> lock_retargeted_feet(const Pairing& pairing, const engine::Motion& source_reduced, double fps,
                                            double contact_epsilon, const engine::Skeleton& target_skeleton,
                                            const engine::Motion& target_motion, const TargetGround& ground,
                                            const FootLockOptions& options) {
  if (source_reduced.frame_count() != target_motion.frame_count())
    return Status::error(format_error("foot lock", 0, "the source and the retargeted clip differ in length",
                                      std::to_string(source_reduced.frame_count()) + " frames",
                                      std::to_string(target_motion.frame_count())));
  const std::vector<unsigned char> labels =
      engine::foot_contacts(pairing.source.reduced.skeleton, source_reduced, pairing.source.feet, pairing.source.height,
                            contact_epsilon, fps);
  FootLockInput in;
  in.skeleton = &target_skeleton;
  in.motion = &target_motion;
  in.feet = paired_feet(pairing, labels, target_motion.frame_count(), ground.soles);
  in.up = pairing.target.up;
  in.ground_height = ground.ground;
  in.floor_height = ground.floor;
  in.height = pairing.target.height;
  in.body_joint = body_joint(pairing.target.reduced, target_skeleton);
  return foot_lock(in, options);
}

}  // namespace p2m::retarget

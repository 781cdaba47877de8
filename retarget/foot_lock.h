// Foot lock: a cleanup of a retargeted clip on the target's own (file) skeleton. Where the mapped source
// foot is in contact, the target foot is pinned at one ground-level position for the whole contact, eased
// on and off over a few frames, reached by leg IK with bone lengths kept, and the root is moved (along the
// ground, then up or down) only as far as the legs need to reach. Each step is a function of its own;
// foot_lock() runs them in order.
#pragma once

#include <optional>
#include <vector>

#include "engine/analysis.h"
#include "engine/leg_ik.h"
#include "engine/math.h"
#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::retarget {

struct FootLockOptions {
  // Hysteresis on the source labels: a break in contact this many frames long or shorter is bridged
  // (the detector flickers at the start and end of a stance), and what remains must last this long.
  int gap_frames = 2;
  int min_contact_frames = 3;
  // Frames before and after a contact over which the foot eases onto / off its pin. On a Fox retarget of a
  // walking clip (raw feet sliding 11x the dog's) jitter was 1.15x raw at 4 frames, 1.09x at 8, 1.09x at 10.
  int blend_frames = 8;
  // Feet out of contact are lifted to the ground where they would be under it.
  bool keep_swing_above_ground = true;
  // The root moves so every moved foot's leg spans, from its limb root to its target, between these
  // fractions of its bone-length sum (at most soft_reach, or the input pose's own span plus reach_margin
  // when that is longer; at least the input pose's own span when that is shorter than min_reach).
  double max_reach = 0.98;
  double min_reach = 0.4;
  // Beyond this fraction of a leg's length the reach is eased (soft IK); 1 turns it off. On Fox retargets of
  // D1_053 / D1_ex03 (600-step model) jitter went from 1.13x / 1.18x raw at 1 to 1.08x / 1.10x at 0.9
  // (0.8: 1.09x, but slide and consistency worse); the feet stay within 0.005 H of their pins.
  double soft_reach = 0.9;
  int root_smooth_frames = 3;  // radius (frames) of the smoothing of the root's offset
  // The root may also move along the ground, at this cost per unit squared against 1 for up and down
  // (root_shift); 0 or less: up and down only (root_offset). A leg left behind by the sliding raw feet then
  // draws the body after its pin instead of lowering it into a crouch. Fox retargets of D1_053 / D1_ex03,
  // hips over the ground (median, raw 0.292 / 0.297 H): up and down only 0.265 / 0.273; cost 1: 0.268 /
  // 0.276; 0.25 with reach_margin 0.03: 0.277 / 0.279 (hips moved along the ground by 0.006 H median,
  // 0.045 H at most; jitter, contact and slide unchanged to 1 %).
  double horizontal_root_cost = 0.25;
  // How much straighter than the input pose has it a leg may be made before the root moves for it (a share
  // of its length; within max_reach). At 0 every pin a little farther than the sliding raw foot lowered the
  // body of a creature that walks on straight legs.
  double reach_margin = 0.03;
  // The root is also raised where the body itself (the joints the legs hang from, and the first joint of a
  // tail or a neck on them) would be under the ground: a Fox lying down as the dog does had its hips and tail
  // base up to 0.03 H under it; the ground clearance (ground_clearance.h) cannot turn those joints.
  bool keep_body_above_ground = true;
  // The joint above the foot (an ankle, a paw's wrist) keeps its local rotation: the IK bends the leg above
  // it and the foot turns rigidly with the shin, so the network's paw angle is kept instead of being bent
  // wherever the solver leaves it. Only for legs of three bones or more (two are left to bend).
  bool keep_foot_bend = true;
  int ik_iterations = engine::kLegIkIterations;
  double ik_tolerance = 1e-5;  // of each leg's length
};

struct FootLockFoot {
  int joint = -1;      // the foot, usually a leaf (joints below it follow it rigidly)
  int limb_root = -1;  // the top of its leg; -1: the child of the foot's nearest branching ancestor
  std::vector<unsigned char> contact;  // per frame of the motion: 1 when its mapped source foot is in contact
  // How far above the ground this foot stands when planted (file units, >= 0): its pins are at the ground
  // plus this, and in swing it is kept above that. A wrist or an ankle carries a paw below it.
  double sole = 0;
};

struct FootLockInput {
  const engine::Skeleton* skeleton = nullptr;  // the target's original (file) skeleton
  const engine::Motion* motion = nullptr;      // its motion as written
  std::vector<FootLockFoot> feet;
  engine::UpAxis up = engine::UpAxis::Y;
  double ground_height = 0;  // where the target's own poses put its feet, along `up`, file units
  // What the body is kept above (keep_body_above_ground): the target's floor (Model::target_floor), at or
  // below the ground; unset: the ground.
  std::optional<double> floor_height;
  double height = 0;         // the target's H, file units
  // The joint whose translation the root offset moves: the file's root, or the body's joint when the file's
  // root stands on the ground under the body (retarget/retarget_clip.h, body_joint).
  int body_joint = 0;
  // Sizes, indices, legs that exist and share no joint, finite numbers, a positive H.
  Status validate() const;
};

// Frames [first, last] over which a foot stays put. A source label at frame t says the foot did not move
// from t-1 to t, so a run of labels [a, b] pins frames [a-1, b].
struct ContactInterval {
  int first = 0, last = 0;
};
std::vector<ContactInterval> contact_intervals(const std::vector<unsigned char>& contact,
                                               const FootLockOptions& options);

// The leg: joints from the limb root down to the foot, parent to child (see FootLockFoot::limb_root).
// Empty when `limb_root` is not an ancestor of `foot`.
std::vector<int> leg_chain(const engine::Skeleton& skeleton, int foot, int limb_root);
// The joints the IK moves: the leg without the joint above the foot when `keep_foot_bend` and the leg has
// three bones or more (each joint then an ancestor of the next, not always its parent), else the leg.
std::vector<int> ik_chain(const std::vector<int>& leg, bool keep_foot_bend);

// One pin per contact: the foot's mean ground-plane position over the contact (the point its sliding
// input stays closest to, so the legs stretch least), at the ground's height.
std::vector<engine::Vec3> pin_positions(const std::vector<engine::Vec3>& foot_track,
                                        const std::vector<ContactInterval>& intervals, int up_axis,
                                        double ground_height);

// Per frame, the correction that takes the foot from its input position to where it should be: inside a
// contact, to the pin; in a swing between two contacts, the correction at the end of the first eased
// (smoothstep) into the one at the start of the next, each fading to 0 over `blend_frames` when the swing
// is longer than twice that; before the first and after the last contact, one fade. Easing the
// corrections, not the positions, keeps the swing's own shape and never jumps from one pin to the next.
std::vector<engine::Vec3> lock_offsets(const std::vector<engine::Vec3>& foot_track,
                                       const std::vector<ContactInterval>& intervals,
                                       const std::vector<engine::Vec3>& pins, int blend_frames);

// Where the foot should be each frame: its input position plus its correction, kept above the ground.
std::vector<engine::Vec3> foot_targets(const std::vector<engine::Vec3>& foot_track,
                                       const std::vector<engine::Vec3>& offsets, int up_axis, double ground_height,
                                       bool keep_above_ground);

// One leg's demand on the root at one frame: its limb root, its target, and the span it may take.
struct LegReach {
  engine::Vec3 limb_root;
  engine::Vec3 target;
  double min_span = 0, max_span = 0;
};
// The vertical root offset closest to 0 that puts every leg's target within its span; a leg with a
// min_span > 0 also keeps its limb root above the target, one with 0 may have it on either side. When no
// offset serves all, the one with the least squared shortfall.
double root_offset(const std::vector<LegReach>& legs, int up_axis);
// The root offset in 3D of least cost horizontal_cost * |horizontal part|^2 + |vertical part|^2 that puts
// every leg's target within its span (the same spans as root_offset's, a leg with min_span > 0 keeping its
// limb root above its target).
// When none serves all, the least cost plus squared shortfall under a large weight. horizontal_cost > 0.
engine::Vec3 root_shift(const std::vector<LegReach>& legs, int up_axis, double horizontal_cost);

// The joints the root offset moves that no leg IK and no ground clearance can lift: the foot-carrying
// joints of the body joint's subtree that are in no leg, and their children in no leg. Sorted.
std::vector<int> body_floor_joints(const engine::Skeleton& skeleton, int body_joint,
                                   const std::vector<std::vector<int>>& legs);
// Per frame, the root offset that brings the lowest of `joints` to the ground: positive when one is under
// it, negative (how far the root may still go down) when all are above, -infinity with no joints. World
// positions [frame * joints_per_frame + joint].
std::vector<double> body_floor_offsets(const std::vector<engine::Vec3>& world, int joints_per_frame,
                                       const std::vector<int>& joints, int up_axis, double ground_height);

// Smooths per-frame root offsets without giving up what they demand: lowering and raising parts are each
// widened by a running min / max over 2 * radius frames, then box-filtered twice over radius.
std::vector<double> smooth_root_offsets(const std::vector<double>& offsets, int radius);

Result<engine::Motion> foot_lock(const FootLockInput& input, const FootLockOptions& options = {});

}  // namespace p2m::retarget

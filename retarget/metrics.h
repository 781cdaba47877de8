// Evaluation metrics of docs/method.md §8. The ground-truth-free ones (jitter, contact
// consistency, foot sliding, precision / recall against a pose set) and the full-reference ones
// (joint angle error, root-relative and global position errors) for data with ground truth.
#pragma once

#include <vector>

#include "engine/math.h"
#include "engine/motion.h"
#include "engine/skeleton.h"

namespace p2m::retarget {

// World positions of a clip, [frame * joints + joint] (engine::clip_world_positions' layout).
struct PositionTrack {
  int frames = 0;
  int joints = 0;
  std::vector<engine::Vec3> p;
  engine::Vec3 at(int frame, int joint) const { return p[static_cast<size_t>(frame) * joints + joint]; }
};
PositionTrack world_track(const engine::Skeleton& skeleton, const engine::Motion& motion);
// Several motions of one skeleton as one track, their frames one after another (a pose set's clips).
PositionTrack world_track(const engine::Skeleton& skeleton, const std::vector<engine::Motion>& motions);

// Mean over joints and t of |p[t+3] - 3 p[t+2] + 3 p[t+1] - p[t]| / H, x 100, at the clip's own
// rate (no per-second scaling). 0 for fewer than 4 frames. A constant-acceleration motion gives 0.
double mean_jitter(const PositionTrack& track, double height);

// The same jitter split in two: of the root joint's own path alone, and of every joint's position
// relative to the root (root translation removed, rotation kept). A retarget that copies the source's
// root path inherits the root's part whatever its poses do, so the second tells the poses apart.
struct JitterSplit {
  double root = 0;           // the root joint only
  double root_relative = 0;  // all joints, positions minus the root's
};
JitterSplit jitter_split(const PositionTrack& track, double height);

// Share (0..1) of (frame, foot) entries where two label sets agree; both are
// engine::foot_contacts outputs with the same feet count and frame count, each side computed with
// its own H. Frame 0 (always 0 on both sides) counts as agreement, as in the paper's detector.
double contact_consistency(const std::vector<unsigned char>& source_labels,
                           const std::vector<unsigned char>& target_labels);

// Foot sliding: the mean ground-plane displacement of a foot from the previous frame, over the
// (frame, foot) entries labelled in contact (labels[frame * feet.size() + k], e.g. the SOURCE's
// labels to judge the target), divided by H and x 100: "percent of the height per frame at the
// clip's rate". `up_axis` is 1 (Y) or 2 (Z). 0 when nothing is in contact.
double foot_sliding(const PositionTrack& track, const std::vector<int>& feet,
                    const std::vector<unsigned char>& labels, double height, int up_axis);

// The ground of a creature: where its own poses put their feet. Per frame the lowest foot's height
// (`up_axis` component), then the median over frames, so a few poses in the air (a jump) or lying with a
// foot tucked under do not move it. 0 for an empty track or no feet.
double ground_height(const PositionTrack& track, const std::vector<int>& feet, int up_axis);

// How far above the ground each foot stands when it is planted, in the creature's own poses: per foot the
// lower quartile over frames of its height above that frame's lowest foot (`up_axis` component), so a foot
// lifted in swing half the time still reads its planted height. The Fox's wrists stand 0.04-0.05 H above
// its hind paws in its Survey and Walk (the paw hangs below the wrist), the elephant's hind toe ends 0.019 H
// above its front feet; most feet read 0. Zeros for an empty track.
std::vector<double> foot_soles(const PositionTrack& track, const std::vector<int>& feet, int up_axis);

// The grounding metrics of docs/method.md §8 on a target track, judged by the SOURCE's contact labels
// (labels[frame * feet.size() + k] for the target foot feet[k]); foot k's heights relative to
// `foot_grounds[k]` (the ground plus its sole, foot_soles), / H.
struct GroundMetrics {
  double contact_height = 0;  // mean |foot height above its ground| / H over labelled (frame, foot)
  double penetration = 0;     // share of frames with some foot more than `tolerance` H below its ground
  double source_contact = 0;  // share of (frame, foot) labelled in contact
  int contact_entries = 0;    // how many (frame, foot) were labelled (the weight of a clip in a mean)
};
GroundMetrics ground_metrics(const PositionTrack& track, const std::vector<int>& feet,
                             const std::vector<unsigned char>& labels, const std::vector<double>& foot_grounds,
                             double height, int up_axis, double tolerance = 0.02);

// Share of frames where any joint of any group is more than `tolerance` H below that group's floor (heights
// along `up_axis`): e.g. the feet against the ground and the rest of the body against a lower floor.
struct JointsAbove {
  std::vector<int> joints;
  double floor = 0;
};
double share_below(const PositionTrack& track, const std::vector<JointsAbove>& groups, double height, int up_axis,
                   double tolerance = 0.02);

// The joints body_penetration looks at: all but those hanging below a foot. A foot joint where toes branch
// (the chicken's Bip01_L_Foot) stands on the ground, the ground is its height, and its toes lie below it by
// construction (in the chicken's own walk, 0.05-0.08 H under it on 62-70 % of frames).
std::vector<int> joints_not_below_feet(const engine::Skeleton& skeleton, const std::vector<int>& feet);

// Poses in the root's frame (root translation and rotation removed) divided by H, root joint
// excluded: pose k is poses[k * (joints - 1) + j - 1].
struct PoseSet {
  int count = 0;
  int joints = 0;  // joints per pose (the skeleton's joints minus the root)
  std::vector<engine::Vec3> p;
};
PoseSet root_relative_poses(const engine::Skeleton& skeleton, const engine::Motion& motion, double height);
PoseSet concat(const std::vector<PoseSet>& sets);

// Pose distance: the mean Euclidean joint distance of two root-relative poses, in units of H.
// For each query pose, the distance to its nearest pose in `set`. Brute force O(K * N * J) with
// early exit: a candidate is abandoned as soon as its partial sum exceeds the best so far.
std::vector<double> nearest_distances(const PoseSet& queries, const PoseSet& set);

// Precision: share of retargeted poses whose nearest training pose is closer than epsilon.
// Recall: share of training poses whose nearest retargeted pose is closer than epsilon.
struct PrecisionRecall {
  std::vector<double> epsilons, precision, recall;
};
PrecisionRecall precision_recall(const PoseSet& retargeted, const PoseSet& training,
                                 const std::vector<double>& epsilons);

// Full-reference metrics; `pred` and `truth` are clips of one skeleton with equal frame counts.
// Mean angle (degrees) of R_pred^-1 R_truth over joints and frames (local rotations).
double joint_angle_error_deg(const engine::Motion& pred, const engine::Motion& truth);
// Mean squared joint distance after removing the root translation and rotation, / H^2, x 1000.
double root_relative_position_error(const engine::Skeleton& skeleton, const engine::Motion& pred,
                                    const engine::Motion& truth, double height);
// The same on global positions, / H^2, x 1000.
double global_position_error(const engine::Skeleton& skeleton, const engine::Motion& pred,
                             const engine::Motion& truth, double height);

}  // namespace p2m::retarget

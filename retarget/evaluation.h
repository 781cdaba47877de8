// The ground-truth-free metrics of docs/method.md §8 for a trained model on one source clip, computed
// on the motion exactly as written (the target's full skeleton, its file root, joints folded above the
// reduced root): jitter, contact consistency, foot sliding, planted-foot height, penetration, and
// precision / recall of the retargeted poses against the model's own target poses.
#pragma once

#include <string>
#include <vector>

#include "engine/clip.h"
#include "engine/status.h"
#include "retarget/metrics.h"
#include "retarget/model.h"

namespace p2m::retarget {

// Precision/recall threshold: mean joint distance / H. On the acceptance runs (6 MANN clips -> Fox and
// elephant, method and baselines) the nearest-pose distances all lie between 0.2 and 0.3 H: every model
// scores 0 at 0.15 H and 100 % at 0.3 H, so the default sits inside that band. The curve is always
// reported beside it (kPoseEpsilons).
constexpr double kDefaultPoseEpsilon = 0.25;
inline const std::vector<double> kPoseEpsilons = {0.05, 0.1, 0.15, 0.2, 0.225, 0.25, 0.275, 0.3};
// A target foot this far below its ground (/ H) counts as penetrating.
constexpr double kPenetrationTolerance = 0.02;

struct ClipMetrics {
  std::string name;
  int frames = 0;                   // at the model's training rate
  double jitter = 0;                // x100, positions / H_T
  double source_jitter = 0;         // the same for the input (a reference point)
  double jitter_root = 0;           // the part of `jitter` of the root's own path (jitter_split)
  double jitter_root_relative = 0;  // the jitter of the positions relative to the root
  double contact_consistency = 0;   // 0..1
  double foot_slide = 0;            // x100, ground-plane foot motion / H_T per frame while the source is in contact
  double source_foot_slide = 0;     // the source's own feet on its contact frames, / H_S (the reference)
  double contact_height = 0;        // mean |target foot height above its ground| / H_T on source contact frames
  double penetration = 0;           // share of frames with a target foot > 0.02 H_T below its ground
  double body_penetration = 0;      // the same for any joint not below a foot (a tail, the hips; not the toes)
  double source_contact = 0;        // share of (frame, foot) where the source is in contact
  int contact_entries = 0;          // how many (frame, foot) the source is in contact: the weight below
  double precision = 0, recall = 0; // at `epsilon`
  std::vector<double> epsilons, precision_curve, recall_curve;
};

// The contact metrics of several clips weighted by their contact entries (a run where the dog's feet
// barely touch the ground weighs little).
struct ContactWeighted {
  double contact_consistency = 0, foot_slide = 0, source_foot_slide = 0, contact_height = 0;
};

// The model's target poses as a pose set (root-relative, / H_T), computed once per evaluation.
PoseSet model_pose_set(const Model& model);

// Metrics of `written`, a clip on the model's target skeleton (what `p2m retarget` writes, or that file
// read back), as the retarget of `source_clip`. The frame counts must agree (both at the training rate).
Result<ClipMetrics> evaluate_written(const Model& model, const engine::Clip& source_clip,
                                     const engine::Clip& written, const PoseSet& target_poses,
                                     double epsilon = kDefaultPoseEpsilon);

// Retargets `clip` (with `options`: raw or cleaned) and evaluates what would be written.
Result<ClipMetrics> evaluate_clip(const Model& model, const engine::Clip& clip, const PoseSet& target_poses,
                                  double epsilon = kDefaultPoseEpsilon, RetargetOptions options = {});

// Mean of every field over clips (curves averaged pointwise).
ClipMetrics mean_metrics(const std::vector<ClipMetrics>& clips);
ContactWeighted contact_weighted(const std::vector<ClipMetrics>& clips);

}  // namespace p2m::retarget

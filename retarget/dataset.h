// The training data of one run: both sides' reduced, resampled, normalized features, the source's foot
// contact labels, the windows cut from them, and the batches train_iteration reads.
#pragma once

#include <string>
#include <vector>

#include "engine/clip.h"
#include "engine/status.h"
#include "retarget/config.h"
#include "retarget/features.h"
#include "retarget/iteration.h"
#include "retarget/pairing.h"

namespace p2m::retarget {

// `clip` must have the skeleton `reference` describes: the same joint count, names and parents. The
// message names the clip's file and the first joint that differs.
Status check_same_skeleton(const engine::Skeleton& reference, const engine::Clip& clip, const std::string& what);

// Every rotation and translation of the clip is finite (readers already check; this guards clips built
// in code). The message names the clip, the frame and the joint.
Status check_finite(const engine::Clip& clip);
// The clip resampled at `fps` keeps to engine::kMaxFrames: a file's frame time can be anything positive
// (a long clip stating 100 s a frame would become millions of frames at 30 fps and never finish).
Status check_resampled_length(const engine::Clip& clip, double fps);

// A clip's motion on its side's reduced skeleton, resampled at `fps` (fps <= 0 keeps the clip's rate:
// target poses are unordered, so they are never interpolated).
engine::Motion reduce_and_resample(const ReducedSkeleton& reduced, const engine::Skeleton& original,
                              const engine::Motion& motion, double fps);

// The per-side constants of the losses: FK skeleton of the reduced skeleton, end-effectors in role order,
// statistics as tensors, chain lengths and the end-effectors' reference positions P0: with `standing`
// (the side's reduced motions) the mean of their standing frames (features.h standing_frames) in the
// canonical body frame (standing_end_effectors), else the rest pose.
// With a grounded anchor the FK measures heights from the ground and turns the root by the side's body
// frame (ModelConfig::grounded_root; features.h RootAnchor).
DomainInfo domain_info(const SidePairing& side, const NormStats& stats, const RootAnchor& anchor = {},
                       const std::vector<engine::Motion>& standing = {});

// The mean position of each end-effector over the standing frames of `motions` (the side's reduced
// motions), in the root frame of the loss FK (fk_tensor.h EndEffectorPositions::root_frame): root at its
// rest offset, the slot's rotation R_root C^-1 undone, so the heading does not count. [E * 3].
std::vector<float> standing_end_effectors(const SidePairing& side, const std::vector<engine::Motion>& motions,
                                          const RootAnchor& anchor);

// Turns a normalized window [channels, frames] (channel-major, as in a batch) about the up axis by
// `angle` radians, as if the clip had been recorded facing elsewhere: the root's orientation (slot 0)
// is premultiplied by the turn and the velocity slot's displacement turned; the height and the joints'
// local rotations do not change. `mean`/`std` are the window's normalization statistics.
void turn_window(float* window, int channels, int frames, double angle, int up_axis, const float* mean,
                 const float* std);

struct Dataset {
  std::vector<ClipFeatures> source;                  // normalized, one per usable clip
  std::vector<std::vector<unsigned char>> contacts;  // per source clip, [frame * F + f] (F = foot roles)
  std::vector<WindowRef> source_windows;
  std::vector<float> target_windows;                 // [N, C_T, T], normalized
  int target_window_count = 0;
  int window = kWindowFrames;
  int feet = 0;
  DomainInfo source_info, target_info;
  std::vector<int> feet_in_ee;                       // indices into the end-effector list

  // B source windows and B target pose windows drawn uniformly with `rng`. Each source window is turned
  // about the up axis by a random angle (turn_window): the headings the clips happen to walk in are not
  // the creature's, and a held-out clip walking another way must not be new to the networks.
  Batch sample(int batch, nn::Rng& rng) const;
};

// Features, labels and windows. `source_motions` are reduced and resampled at train.fps (reduce_and_resample),
// `source_features` / `target_features` their un-normalized features; `source_names` name the clips
// in messages. Clips shorter than one window are skipped; none left is an error.
Result<Dataset> build_dataset(const Pairing& pairing, const std::vector<engine::Motion>& source_motions,
                              const std::vector<ClipFeatures>& source_features,
                              const std::vector<std::string>& source_names,
                              const std::vector<ClipFeatures>& target_features, const NormStats& source_stats,
                              const NormStats& target_stats, const TrainConfig& train,
                              const RootAnchor& source_anchor = {}, const RootAnchor& target_anchor = {});

}  // namespace p2m::retarget

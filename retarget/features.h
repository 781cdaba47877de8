// Motion features of docs/method.md §1: per frame, 6D local rotations of every joint (slot 0
// the root) plus a velocity slot; normalization, windows, constant joints, and the way back.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/math.h"
#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::retarget {

constexpr int kChannelsPerSlot = 6;
constexpr int kWindowFrames = 64;
constexpr double kFeatureFps = 30.0;
constexpr float kMinStd = 1e-5f;

// One clip's features, frame-major: data[frame * channels() + slot * 6 + c].
// Slots 0..J-1 hold joint j's local rotation in 6D; slot J holds the root: its two horizontal channels
// the world displacement to the next frame (zero on the last frame, and zero for target poses), its up
// channel the root's height above the creature's ground (absolute, so it cannot drift; target poses
// have it too). Channels 3..5 are zero padding.
struct ClipFeatures {
  int slots = 0;  // J + 1
  int frames = 0;
  double fps = kFeatureFps;
  std::vector<float> data;
  int channels() const { return slots * kChannelsPerSlot; }
  int velocity_slot() const { return slots - 1; }
  float at(int frame, int slot, int c) const {
    return data[static_cast<size_t>(frame) * channels() + static_cast<size_t>(slot) * kChannelsPerSlot + c];
  }
};

// Where the up channel of the velocity slot is measured from: the side's up axis (1 Y, 2 Z) and the up
// coordinate of its ground (where its own clips put their feet). up_axis -1 is the original (docs/method.md §1)
// slot, every channel a displacement (ModelConfig::grounded_root false).
// `frame` is the side's body frame C (world <- canonical: standing, facing +Z when Y is up): slot 0 holds
// R_root * C^-1, the root's rotation away from that body frame, so that the residual that copies the
// source's root onto the target copies a turn or a tilt, not the source file's axis conventions.
struct RootAnchor {
  int up_axis = -1;
  double ground = 0;
  engine::Quat frame{};
  bool grounded() const { return up_axis >= 0; }
};

// A frame counts as standing (for body_frame) when its root stands at least this share of the tallest
// frame's height above its own lowest joint: sitting, lying and rolling frames fall below it.
constexpr double kStandingShare = 0.8;

// The frames of `motions` in which the side stands, as (motion, frame) pairs: its root at least
// kStandingShare of the tallest frame's height above that frame's lowest joint.
std::vector<std::pair<int, int>> standing_frames(const engine::Skeleton& skeleton,
                                                 const std::vector<engine::Motion>& motions, int up_axis);

// The body frame C of a side, over all its frames: per standing frame, the root's world rotation turned
// about the up axis so that the pose's forward (root -> `head` end-effector, on the ground plane) becomes
// the canonical forward (the axis after the up axis, cyclically: +Z for Y up, +X for Z up); the mean of
// those rotations. One frame is a poor reference: a clip that starts sitting, or a leap of a run, would
// tilt every retarget by that pose's tilt. Identity when there are no frames or no head.
engine::Quat body_frame(const engine::Skeleton& skeleton, const std::vector<engine::Motion>& motions, int head,
                        int up_axis);

// The clip resampled at `fps` over the same duration (slerp rotations, lerp translations); the
// last sample is at or before the clip's end. Frame count = resampled_frame_count(motion, fps).
engine::Motion resample(const engine::Skeleton& skeleton, const engine::Motion& motion, double fps);
// floor(duration * fps) + 1 (0 for an empty clip), as a double so that a clip whose frame time makes
// it too long to hold can be told before it is resampled (dataset.h check_resampled_length).
double resampled_frame_count(const engine::Motion& motion, double fps);

// Features of a clip at `fps` (resampled first when the clip's rate differs by more than 1e-6).
// `with_velocity` false gives a target pose set: no horizontal displacement, only the root's height.
ClipFeatures motion_features(const engine::Skeleton& skeleton, const engine::Motion& motion,
                             double fps = kFeatureFps, bool with_velocity = true, RootAnchor anchor = {});

// Per (slot, channel) mean and standard deviation (population) over every frame of every clip;
// a std below kMinStd becomes 1 so constant channels pass through unscaled.
struct NormStats {
  std::vector<float> mean;
  std::vector<float> std;
  int slots() const { return static_cast<int>(mean.size()) / kChannelsPerSlot; }
};
NormStats compute_stats(const std::vector<ClipFeatures>& clips);

// The coupling of docs/method.md §1: the target's root-orientation statistics (slot 0) are the
// source's, and its horizontal velocity statistics the source's scaled by h_T / h_S. The root height
// (channel `up_axis` of the velocity slot) keeps the target's own statistics, from its poses: the
// residual then maps the source's height, in its own spread, onto the target's.
void couple_target_stats(const NormStats& source, NormStats* target, double target_over_source_h, int up_axis = 1);

void normalize(const NormStats& stats, ClipFeatures* clip);
void denormalize(const NormStats& stats, ClipFeatures* clip);

// Windows of `length` frames at stride `stride` inside each clip, never across clips.
struct WindowRef {
  int clip = 0;
  int start = 0;
};
std::vector<WindowRef> window_starts(const std::vector<ClipFeatures>& clips, int length = kWindowFrames,
                                     int stride = 1);
// Copies one window as [C, T] (channel-major, T = length): out[c * length + t].
void copy_window(const ClipFeatures& clip, int start, int length, float* out);

// Target poses for the pose discriminator: every frame of every clip pooled, shuffled with a
// fixed-seed generator and cut into windows [C, length] laid one after another. A pose set
// smaller than one window is cycled (reshuffled each pass) to fill one window; otherwise the
// remainder that does not fill a window is dropped. Returns the number of windows written.
int shuffled_pose_windows(const std::vector<ClipFeatures>& poses, int length, std::uint64_t seed,
                          std::vector<float>* out);

// Joints whose 6D rotation never moves (max |x - x_frame0| <= tolerance over all frames):
// the generator fixes them to `values` at its output.
struct ConstantJoints {
  std::vector<int> joints;
  std::vector<std::array<float, 6>> values;
};
ConstantJoints constant_joints(const std::vector<ClipFeatures>& clips, float tolerance = 1e-6f);

// Back to a Motion on `skeleton` (un-normalized features): rotations by Gram-Schmidt from 6D,
// non-root translations = the skeleton's rest offsets; the root's horizontal translation is
// `root_start`'s plus the cumulative sum of the velocity slot (p[0] = root_start, p[t+1] = p[t] + v[t]),
// its up coordinate the ground plus the height channel.
Result<engine::Motion> features_to_motion(const engine::Skeleton& skeleton, const ClipFeatures& features,
                                          engine::Vec3 root_start, RootAnchor anchor = {});

}  // namespace p2m::retarget

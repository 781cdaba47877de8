// Features <-> motion, normalization statistics, windows and constant-joint detection.
#include "retarget/features.h"

#include "engine/kinematics.h"

#include <algorithm>
#include "engine/check.h"
#include <cmath>
#include <numeric>
#include <random>
#include <string>

namespace p2m::retarget {

using engine::Motion;
using engine::MotionDesc;
using engine::Quat;
using engine::Skeleton;
using engine::Vec3;

double resampled_frame_count(const Motion& motion, double fps) {
  const int n = motion.frame_count();
  if (n == 0) return 0;
  // The small slack keeps an exact multiple (e.g. 2 s at 30 fps) from losing its last frame.
  return std::floor((n - 1) * motion.frame_time_s() * fps + 1e-6) + 1;
}

Motion resample(const Skeleton& skeleton, const Motion& motion, double fps) {
  const int n = motion.frame_count();
  const int joints = motion.joint_count();
  MotionDesc d;
  d.frame_time_s = 1.0 / fps;
  d.joint_count = joints;
  d.frame_count = static_cast<int>(resampled_frame_count(motion, fps));
  d.local_translations.resize(static_cast<size_t>(d.frame_count) * joints);
  d.local_rotations.resize(d.local_translations.size());
  for (int k = 0; k < d.frame_count; ++k) {
    const double src = std::min(k / fps / motion.frame_time_s(), static_cast<double>(n - 1));
    const int f0 = std::min(static_cast<int>(std::floor(src)), n - 1);
    const int f1 = std::min(f0 + 1, n - 1);
    const double a = src - f0;
    for (int j = 0; j < joints; ++j) {
      const size_t i = static_cast<size_t>(k) * joints + j;
      d.local_translations[i] = motion.translation(f0, j) * (1 - a) + motion.translation(f1, j) * a;
      d.local_rotations[i] = engine::slerp(motion.rotation(f0, j), motion.rotation(f1, j), a);
    }
  }
  auto built = Motion::build(std::move(d), skeleton, "resample");
  // Interpolating finite, valid samples cannot fail; an empty clip stays empty.
  return built ? *built : motion;
}

ClipFeatures motion_features(const Skeleton& skeleton, const Motion& input, double fps, bool with_velocity,
                             RootAnchor anchor) {
  const bool same_rate = std::fabs(input.fps() - fps) <= 1e-6;
  const Motion motion = same_rate ? input : resample(skeleton, input, fps);
  ClipFeatures f;
  const int joints = motion.joint_count();
  f.slots = joints + 1;
  f.frames = motion.frame_count();
  f.fps = fps;
  f.data.assign(static_cast<size_t>(f.frames) * f.channels(), 0.0f);
  for (int t = 0; t < f.frames; ++t) {
    float* row = f.data.data() + static_cast<size_t>(t) * f.channels();
    for (int j = 0; j < joints; ++j) {
      const Quat r = j == 0 && anchor.grounded() ? motion.rotation(t, 0) * engine::conjugate(anchor.frame) : motion.rotation(t, j);
      const auto six = engine::to_6d(r);
      for (int c = 0; c < kChannelsPerSlot; ++c) row[j * kChannelsPerSlot + c] = static_cast<float>(six[c]);
    }
    float* root = row + joints * kChannelsPerSlot;
    if (with_velocity && t + 1 < f.frames) {
      const Vec3 v = motion.root_translation(t + 1) - motion.root_translation(t);
      for (int c = 0; c < 3; ++c) root[c] = static_cast<float>(v[c]);
    }
    if (anchor.grounded())
      root[anchor.up_axis] = static_cast<float>(motion.root_translation(t)[anchor.up_axis] - anchor.ground);
  }
  return f;
}

NormStats compute_stats(const std::vector<ClipFeatures>& clips) {
  NormStats s;
  const int channels = clips.empty() ? 0 : clips.front().channels();
  std::vector<double> sum(static_cast<size_t>(channels), 0.0), sum_sq(static_cast<size_t>(channels), 0.0);
  double count = 0;
  // Two passes (mean, then squared deviations) avoid the cancellation of sum_sq - n * mean^2
  // on channels like the root position scale.
  for (const auto& clip : clips) {
    for (int t = 0; t < clip.frames; ++t)
      for (int c = 0; c < channels; ++c) sum[c] += clip.data[static_cast<size_t>(t) * channels + c];
    count += clip.frames;
  }
  s.mean.assign(static_cast<size_t>(channels), 0.0f);
  s.std.assign(static_cast<size_t>(channels), 1.0f);
  if (count == 0) return s;
  std::vector<double> mean(static_cast<size_t>(channels));
  for (int c = 0; c < channels; ++c) mean[c] = sum[c] / count;
  for (const auto& clip : clips)
    for (int t = 0; t < clip.frames; ++t)
      for (int c = 0; c < channels; ++c) {
        const double d = clip.data[static_cast<size_t>(t) * channels + c] - mean[c];
        sum_sq[c] += d * d;
      }
  for (int c = 0; c < channels; ++c) {
    s.mean[c] = static_cast<float>(mean[c]);
    const float sd = static_cast<float>(std::sqrt(sum_sq[c] / count));
    s.std[c] = sd < kMinStd ? 1.0f : sd;
  }
  return s;
}

void couple_target_stats(const NormStats& source, NormStats* target, double ratio, int up_axis) {
  const int k = kChannelsPerSlot;
  P2M_CHECK(source.mean.size() >= 2 * k && target->mean.size() >= 2 * k,
            "compute_stats on non-empty source and target clips before coupling them");
  for (int c = 0; c < k; ++c) {
    target->mean[c] = source.mean[c];
    target->std[c] = source.std[c];
  }
  const size_t src_v = source.mean.size() - k, dst_v = target->mean.size() - k;
  for (int c = 0; c < k; ++c) {
    if (c == up_axis) continue;
    target->mean[dst_v + c] = static_cast<float>(source.mean[src_v + c] * ratio);
    target->std[dst_v + c] = static_cast<float>(source.std[src_v + c] * ratio);
  }
}

void normalize(const NormStats& s, ClipFeatures* clip) {
  const int channels = clip->channels();
  for (int t = 0; t < clip->frames; ++t) {
    float* row = clip->data.data() + static_cast<size_t>(t) * channels;
    for (int c = 0; c < channels; ++c) row[c] = (row[c] - s.mean[c]) / s.std[c];
  }
}

void denormalize(const NormStats& s, ClipFeatures* clip) {
  const int channels = clip->channels();
  for (int t = 0; t < clip->frames; ++t) {
    float* row = clip->data.data() + static_cast<size_t>(t) * channels;
    for (int c = 0; c < channels; ++c) row[c] = row[c] * s.std[c] + s.mean[c];
  }
}

std::vector<WindowRef> window_starts(const std::vector<ClipFeatures>& clips, int length, int stride) {
  std::vector<WindowRef> out;
  for (int i = 0; i < static_cast<int>(clips.size()); ++i)
    for (int s = 0; s + length <= clips[i].frames; s += stride) out.push_back({i, s});
  return out;
}

void copy_window(const ClipFeatures& clip, int start, int length, float* out) {
  const int channels = clip.channels();
  for (int t = 0; t < length; ++t) {
    const float* row = clip.data.data() + static_cast<size_t>(start + t) * channels;
    for (int c = 0; c < channels; ++c) out[static_cast<size_t>(c) * length + t] = row[c];
  }
}

int shuffled_pose_windows(const std::vector<ClipFeatures>& poses, int length, std::uint64_t seed,
                          std::vector<float>* out) {
  std::vector<const float*> rows;
  int channels = 0;
  for (const auto& clip : poses) {
    channels = clip.channels();
    for (int t = 0; t < clip.frames; ++t) rows.push_back(clip.data.data() + static_cast<size_t>(t) * channels);
  }
  out->clear();
  if (rows.empty() || length <= 0) return 0;
  // Our own Fisher-Yates on mt19937_64: std::shuffle's sequence differs between standard
  // libraries, and runs with the same seed must be identical everywhere.
  std::mt19937_64 rng(seed);
  const auto shuffle = [&](std::vector<int>& idx) {
    for (size_t i = idx.size(); i > 1; --i) {
      const size_t j = static_cast<size_t>(rng() % i);
      std::swap(idx[i - 1], idx[j]);
    }
  };
  const int n = static_cast<int>(rows.size());
  const int windows = std::max(1, n / length);
  std::vector<int> order;
  std::vector<int> perm(static_cast<size_t>(n));
  while (static_cast<int>(order.size()) < windows * length) {
    std::iota(perm.begin(), perm.end(), 0);
    shuffle(perm);
    order.insert(order.end(), perm.begin(), perm.end());
  }
  out->assign(static_cast<size_t>(windows) * channels * length, 0.0f);
  for (int w = 0; w < windows; ++w) {
    float* dst = out->data() + static_cast<size_t>(w) * channels * length;
    for (int t = 0; t < length; ++t) {
      const float* row = rows[order[static_cast<size_t>(w) * length + t]];
      for (int c = 0; c < channels; ++c) dst[static_cast<size_t>(c) * length + t] = row[c];
    }
  }
  return windows;
}

ConstantJoints constant_joints(const std::vector<ClipFeatures>& clips, float tolerance) {
  ConstantJoints out;
  const ClipFeatures* first = nullptr;
  for (const auto& c : clips)
    if (c.frames > 0) {
      first = &c;
      break;
    }
  if (!first) return out;
  const int joints = first->slots - 1;
  for (int j = 0; j < joints; ++j) {
    std::array<float, 6> ref{};
    for (int c = 0; c < kChannelsPerSlot; ++c) ref[c] = first->at(0, j, c);
    bool still = true;
    for (const auto& clip : clips) {
      for (int t = 0; t < clip.frames && still; ++t)
        for (int c = 0; c < kChannelsPerSlot; ++c)
          if (std::fabs(clip.at(t, j, c) - ref[c]) > tolerance) {
            still = false;
            break;
          }
      if (!still) break;
    }
    if (still) {
      out.joints.push_back(j);
      out.values.push_back(ref);
    }
  }
  return out;
}

namespace {

// The root's world rotation turned about the up axis so that the pose faces the canonical forward.
Quat facing_forward(const engine::WorldPose& w, int head, int up_axis) {
  Vec3 f = w.positions[head] - w.positions[0];
  f[up_axis] = 0;
  const int forward_axis = (up_axis + 1) % 3;  // Y up: Z forward; Z up: X forward
  const int side_axis = (up_axis + 2) % 3;
  // The yaw taking f to the canonical forward: angle measured about the up axis from forward toward side.
  const double angle = std::atan2(f[side_axis], f[forward_axis]);
  Vec3 up{};
  up[up_axis] = 1;
  const Quat yaw = engine::length(f) > 0 ? engine::axis_angle(up, -angle) : Quat{};
  return engine::normalize(yaw * w.rotations[0]);
}

}  // namespace

std::vector<std::pair<int, int>> standing_frames(const Skeleton& skeleton, const std::vector<Motion>& motions,
                                                 int up_axis) {
  std::vector<std::pair<int, int>> frames;
  std::vector<double> stands;  // how high the root stands above the frame's lowest joint
  for (size_t i = 0; i < motions.size(); ++i)
    for (int t = 0; t < motions[i].frame_count(); ++t) {
      const engine::WorldPose w = engine::world_pose(skeleton, motions[i], t);
      double lowest = w.positions[0][up_axis];
      for (const Vec3& p : w.positions) lowest = std::min(lowest, p[up_axis]);
      frames.emplace_back(static_cast<int>(i), t);
      stands.push_back(w.positions[0][up_axis] - lowest);
    }
  const double tallest = stands.empty() ? 0.0 : *std::max_element(stands.begin(), stands.end());
  std::vector<std::pair<int, int>> out;
  for (size_t k = 0; k < frames.size(); ++k)
    if (stands[k] >= kStandingShare * tallest) out.push_back(frames[k]);
  return out;
}

Quat body_frame(const Skeleton& skeleton, const std::vector<Motion>& motions, int head, int up_axis) {
  if (head < 0 || head >= skeleton.joint_count()) return {};
  // Rotations near each other average well as sign-aligned quaternions, normalized.
  Quat sum{0, 0, 0, 0}, first{};
  bool any = false;
  for (const auto& [m, t] : standing_frames(skeleton, motions, up_axis)) {
    const Quat q = facing_forward(engine::world_pose(skeleton, motions[static_cast<size_t>(m)], t), head, up_axis);
    if (!any) first = q, any = true;
    const double sign = engine::dot(q, first) < 0 ? -1.0 : 1.0;
    sum.w += sign * q.w, sum.x += sign * q.x, sum.y += sign * q.y, sum.z += sign * q.z;
  }
  return any ? engine::normalize(sum) : Quat{};
}

Result<Motion> features_to_motion(const Skeleton& skeleton, const ClipFeatures& f, Vec3 root_start, RootAnchor anchor) {
  const int joints = skeleton.joint_count();
  if (f.slots != joints + 1) {
    return Status::error(format_error("features", 0, "slot count does not match the skeleton",
                                      std::to_string(joints + 1) + " slots", std::to_string(f.slots)));
  }
  if (static_cast<size_t>(f.frames) * f.channels() != f.data.size() || !(f.fps > 0)) {
    return Status::error(format_error("features", 0, "feature buffer size or rate is inconsistent",
                                      std::to_string(static_cast<size_t>(f.frames) * f.channels()) + " floats",
                                      std::to_string(f.data.size())));
  }
  MotionDesc d;
  d.frame_time_s = 1.0 / f.fps;
  d.frame_count = f.frames;
  d.joint_count = joints;
  d.local_translations.resize(static_cast<size_t>(f.frames) * joints);
  d.local_rotations.resize(d.local_translations.size());
  Vec3 root = root_start;
  const int v = f.velocity_slot();
  for (int t = 0; t < f.frames; ++t) {
    if (anchor.grounded()) root[anchor.up_axis] = anchor.ground + f.at(t, v, anchor.up_axis);
    for (int j = 0; j < joints; ++j) {
      std::array<double, 6> six{};
      for (int c = 0; c < kChannelsPerSlot; ++c) six[c] = f.at(t, j, c);
      const size_t i = static_cast<size_t>(t) * joints + j;
      d.local_rotations[i] = engine::from_matrix(engine::matrix_from_6d(six));
      if (j == 0 && anchor.grounded()) d.local_rotations[i] = engine::normalize(d.local_rotations[i] * anchor.frame);
      d.local_translations[i] = j == 0 ? root : skeleton.rest_offset(j);
    }
    root += Vec3{f.at(t, v, 0), f.at(t, v, 1), f.at(t, v, 2)};  // the up component is overwritten next frame
  }
  return Motion::build(std::move(d), skeleton, "features");
}

}  // namespace p2m::retarget

// Building a run's dataset from reduced clips, and drawing batches from it.
#include "retarget/dataset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/analysis.h"
#include "engine/kinematics.h"
#include "retarget/metrics.h"

namespace p2m::retarget {

Status check_same_skeleton(const engine::Skeleton& reference, const engine::Clip& clip, const std::string& what) {
  const engine::Skeleton& sk = clip.skeleton;
  const std::string file = clip.source.empty() ? clip.name : clip.source;
  if (sk.joint_count() != reference.joint_count())
    return Status::error(format_error(file, 0, "the skeleton is not " + what,
                                      std::to_string(reference.joint_count()) + " joints",
                                      std::to_string(sk.joint_count()) + " joints"));
  for (int j = 0; j < sk.joint_count(); ++j) {
    if (sk.name(j) != reference.name(j))
      return Status::error(format_error(file, 0, "the skeleton is not " + what + " (joint " + std::to_string(j) + ")",
                                        "'" + reference.name(j) + "'", "'" + sk.name(j) + "'"));
    if (sk.parent(j) != reference.parent(j)) {
      auto pname = [](const engine::Skeleton& s, int j2) { return s.parent(j2) < 0 ? std::string("none") : "'" + s.name(s.parent(j2)) + "'"; };
      return Status::error(format_error(file, 0, "the skeleton is not " + what + " (parent of '" + sk.name(j) + "')",
                                        pname(reference, j), pname(sk, j)));
    }
  }
  return Status::ok();
}

Status check_finite(const engine::Clip& clip) {
  const engine::Motion& m = clip.motion;
  for (int f = 0; f < m.frame_count(); ++f)
    for (int j = 0; j < m.joint_count(); ++j)
      if (!engine::is_finite(m.translation(f, j)) || !engine::is_finite(m.rotation(f, j)))
        return Status::error(format_error(clip.source.empty() ? clip.name : clip.source, 0,
                                          "non-finite value at frame " + std::to_string(f) + ", joint '" +
                                              clip.skeleton.name(j) + "'",
                                          "finite numbers", "NaN or Inf"));
  return Status::ok();
}

Status check_resampled_length(const engine::Clip& clip, double fps) {
  const engine::Motion& m = clip.motion;
  const double frames = resampled_frame_count(m, fps);
  if (frames <= engine::kMaxFrames) return Status::ok();
  char found[160];
  std::snprintf(found, sizeof found, "%.4g frames (%d frames of %g s)", frames, m.frame_count(), m.frame_time_s());
  return Status::error(format_error(clip.source.empty() ? clip.name : clip.source, 0, "clip too long once resampled",
                                    "at most " + std::to_string(engine::kMaxFrames) + " frames at " + std::to_string(static_cast<int>(fps)) + " fps",
                                    found));
}

engine::Motion reduce_and_resample(const ReducedSkeleton& reduced, const engine::Skeleton& original,
                              const engine::Motion& motion, double fps) {
  engine::Motion m = reduce_motion(reduced, original, motion);
  if (fps > 0 && std::fabs(m.fps() - fps) > 1e-6) m = resample(reduced.skeleton, m, fps);
  return m;
}

std::vector<float> standing_end_effectors(const SidePairing& side, const std::vector<engine::Motion>& motions,
                                          const RootAnchor& anchor) {
  const engine::Skeleton& sk = side.reduced.skeleton;
  const engine::Vec3 o = sk.rest_offset(0);
  std::vector<engine::Vec3> sum(side.end_effectors.size());
  int n = 0;
  for (const auto& [m, t] : standing_frames(sk, motions, engine::up_index(kReducedUp))) {
    const engine::WorldPose w = engine::world_pose(sk, motions[static_cast<size_t>(m)], t);
    // The slot's rotation r = R_root C^-1 undone: the pose in the canonical body frame, heading removed.
    const engine::Quat undo = engine::conjugate(engine::normalize(w.rotations[0] * engine::conjugate(anchor.frame)));
    for (size_t e = 0; e < sum.size(); ++e)
      sum[e] = sum[e] + o + engine::rotate(undo, w.positions[side.end_effectors[e]] - w.positions[0]);
    ++n;
  }
  std::vector<float> out;
  for (const engine::Vec3& p : sum)
    for (int a = 0; a < 3; ++a) out.push_back(static_cast<float>(n > 0 ? p[a] / n : 0.0));
  return out;
}

DomainInfo domain_info(const SidePairing& side, const NormStats& stats, const RootAnchor& anchor,
                       const std::vector<engine::Motion>& standing) {
  DomainInfo d;
  const engine::Skeleton& sk = side.reduced.skeleton;
  d.skeleton.parents = sk.parents();
  for (int j = 0; j < sk.joint_count(); ++j)
    for (int c = 0; c < 3; ++c) d.skeleton.offsets.push_back(static_cast<float>(sk.rest_offset(j)[c]));
  d.skeleton.end_effectors = side.end_effectors;
  if (anchor.grounded()) {
    d.skeleton.up_axis = anchor.up_axis;
    const engine::Mat3 c = engine::to_matrix(anchor.frame);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) d.skeleton.root_frame.push_back(static_cast<float>(c[r][k]));
  }
  const int channels = static_cast<int>(stats.mean.size());
  d.mean = nn::Tensor::from(nn::Shape{channels}, stats.mean);
  d.std = nn::Tensor::from(nn::Shape{channels}, stats.std);
  d.chain_lengths = chain_lengths(d.skeleton);
  d.soles.assign(side.end_effectors.size(), 0.0f);
  if (!standing.empty()) {
    const std::vector<double> soles =
        foot_soles(world_track(sk, standing), side.feet, engine::up_index(kReducedUp));  // reduced: Y-up
    for (size_t e = 0; e < side.end_effectors.size(); ++e)
      for (size_t k = 0; k < side.feet.size(); ++k)
        if (side.end_effectors[e] == side.feet[k]) d.soles[e] = static_cast<float>(soles[k]);
    d.reference_positions = standing_end_effectors(side, standing, anchor);
    return d;
  }
  d.reference_positions = rest_positions(d.skeleton);
  if (!d.skeleton.root_frame.empty()) {
    // In the canonical body frame, like the FK's root-frame positions: offset_0 + C (P0 - offset_0).
    const engine::Vec3 o = sk.rest_offset(0);
    for (size_t e = 0; e + 2 < d.reference_positions.size(); e += 3) {
      const engine::Vec3 p{d.reference_positions[e], d.reference_positions[e + 1], d.reference_positions[e + 2]};
      const engine::Vec3 q = o + engine::rotate(anchor.frame, p - o);
      for (int a = 0; a < 3; ++a) d.reference_positions[e + a] = static_cast<float>(q[a]);
    }
  }
  return d;
}

Result<Dataset> build_dataset(const Pairing& pairing, const std::vector<engine::Motion>& source_motions,
                              const std::vector<ClipFeatures>& source_features,
                              const std::vector<std::string>& source_names,
                              const std::vector<ClipFeatures>& target_features, const NormStats& source_stats,
                              const NormStats& target_stats, const TrainConfig& train,
                              const RootAnchor& source_anchor, const RootAnchor& target_anchor) {
  Dataset d;
  d.window = train.window;
  d.feet = static_cast<int>(pairing.foot_roles.size());
  for (Role r : pairing.foot_roles)
    d.feet_in_ee.push_back(static_cast<int>(std::find(pairing.ee_roles.begin(), pairing.ee_roles.end(), r) -
                                            pairing.ee_roles.begin()));
  const engine::Skeleton& sk = pairing.source.reduced.skeleton;
  std::string too_short;
  for (size_t i = 0; i < source_features.size(); ++i) {
    if (source_features[i].frames < train.window) {
      too_short += (too_short.empty() ? "" : ", ") + source_names[i] + " (" +
                   std::to_string(source_features[i].frames) + ")";
      continue;
    }
    ClipFeatures f = source_features[i];
    normalize(source_stats, &f);
    d.source.push_back(std::move(f));
    d.contacts.push_back(engine::foot_contacts(sk, source_motions[i], pairing.source.feet, pairing.source.height,
                                               train.contact_epsilon, train.fps));
  }
  if (d.source.empty())
    return Status::error(format_error(source_names.empty() ? "source" : source_names.front(), 0,
                                      "no source clip is long enough for one training window",
                                      "at least " + std::to_string(train.window) + " frames at " +
                                          std::to_string(static_cast<int>(train.fps)) + " fps",
                                      too_short.empty() ? "no clips" : too_short));
  d.source_windows = window_starts(d.source, train.window, 1);

  std::vector<ClipFeatures> poses = target_features;
  for (ClipFeatures& p : poses) normalize(target_stats, &p);
  d.target_window_count = shuffled_pose_windows(poses, train.window, train.seed, &d.target_windows);
  if (d.target_window_count <= 0)
    return Status::error(format_error("target", 0, "the target files hold no usable poses", "at least one pose",
                                      "none"));
  // The end-effector offsets are measured from each side's mean standing pose (not the file's rest
  // pose: MANN's is the dog lying flat, legs forward, while the Fox's bind pose stands).
  std::vector<engine::Motion> pose_motions;
  for (const ClipFeatures& f : target_features)
    if (auto m = features_to_motion(pairing.target.reduced.skeleton, f, {}, target_anchor)) pose_motions.push_back(std::move(*m));
  d.source_info = domain_info(pairing.source, source_stats, source_anchor, source_motions);
  d.target_info = domain_info(pairing.target, target_stats, target_anchor, pose_motions);
  return d;
}

void turn_window(float* window, int channels, int frames, double angle, int up_axis, const float* mean,
                 const float* std) {
  engine::Vec3 up{};
  up[up_axis] = 1;
  const engine::Mat3 turn = engine::to_matrix(engine::axis_angle(up, angle));
  const auto value = [&](int c, int t) { return window[static_cast<size_t>(c) * frames + t] * std[c] + mean[c]; };
  const auto store = [&](int c, int t, double v) {
    window[static_cast<size_t>(c) * frames + t] = static_cast<float>((v - mean[c]) / std[c]);
  };
  const int velocity = channels - kChannelsPerSlot;
  for (int t = 0; t < frames; ++t) {
    // Slot 0 holds the first two rows of the root's rotation; the rows of turn * R mix all three.
    const engine::Vec3 r0{value(0, t), value(1, t), value(2, t)}, r1{value(3, t), value(4, t), value(5, t)};
    const engine::Vec3 r2 = engine::cross(r0, r1);
    engine::Mat3 r;
    r[0] = {r0.x, r0.y, r0.z};
    r[1] = {r1.x, r1.y, r1.z};
    r[2] = {r2.x, r2.y, r2.z};
    const engine::Mat3 turned = turn * r;
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 3; ++k) store(3 * i + k, t, turned[i][k]);
    const engine::Vec3 v = turn * engine::Vec3{value(velocity, t), value(velocity + 1, t), value(velocity + 2, t)};
    for (int i = 0; i < 3; ++i) store(velocity + i, t, v[i]);
  }
}

Batch Dataset::sample(int batch, nn::Rng& rng) const {
  Batch b;
  const int cs = source.front().channels();
  const int ct = target_info.mean.dim(0);
  const int t = window;
  b.source = nn::Tensor::empty(nn::Shape{batch, cs, t});
  b.target_poses = nn::Tensor::empty(nn::Shape{batch, ct, t});
  b.source_contacts = nn::Tensor::empty(nn::Shape{batch, t, feet});
  for (int i = 0; i < batch; ++i) {
    const WindowRef& w = source_windows[rng.below(static_cast<uint32_t>(source_windows.size()))];
    float* slot = b.source.data() + static_cast<size_t>(i) * cs * t;
    copy_window(source[w.clip], w.start, t, slot);
    const double turn = 2.0 * engine::kPi * rng.uniform();
    turn_window(slot, cs, t, turn, engine::up_index(kReducedUp), source_info.mean.data(), source_info.std.data());
    const std::vector<unsigned char>& c = contacts[w.clip];
    float* dst = b.source_contacts.data() + static_cast<size_t>(i) * t * feet;
    for (int k = 0; k < t * feet; ++k) dst[k] = c[static_cast<size_t>(w.start) * feet + k];
    const uint32_t pick = rng.below(static_cast<uint32_t>(target_window_count));
    const float* src = target_windows.data() + static_cast<size_t>(pick) * ct * t;
    std::copy(src, src + static_cast<size_t>(ct) * t, b.target_poses.data() + static_cast<size_t>(i) * ct * t);
  }
  b.source_info = source_info;
  b.target_info = target_info;
  b.feet = feet_in_ee;
  return b;
}

}  // namespace p2m::retarget

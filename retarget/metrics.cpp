// Metrics over FK positions: jitter, contacts, sliding, pose-set precision / recall, errors.
#include "retarget/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/check.h"
#include "engine/kinematics.h"

namespace p2m::retarget {

using engine::Vec3;

PositionTrack world_track(const engine::Skeleton& skeleton, const engine::Motion& motion) {
  return {motion.frame_count(), skeleton.joint_count(), engine::clip_world_positions(skeleton, motion)};
}

PositionTrack world_track(const engine::Skeleton& skeleton, const std::vector<engine::Motion>& motions) {
  PositionTrack all;
  all.joints = skeleton.joint_count();
  for (const engine::Motion& m : motions) {
    const PositionTrack t = world_track(skeleton, m);
    all.frames += t.frames;
    all.p.insert(all.p.end(), t.p.begin(), t.p.end());
  }
  return all;
}

namespace {

// p[t+3] - 3 p[t+2] + 3 p[t+1] - p[t] of one joint (docs/method.md §8's jitter term).
Vec3 third_difference(const PositionTrack& tr, int t, int j) {
  return tr.at(t + 3, j) - 3.0 * tr.at(t + 2, j) + 3.0 * tr.at(t + 1, j) - tr.at(t, j);
}

}  // namespace

double mean_jitter(const PositionTrack& tr, double height) {
  if (tr.frames < 4 || tr.joints == 0) return 0;
  double sum = 0;
  for (int t = 0; t + 3 < tr.frames; ++t)
    for (int j = 0; j < tr.joints; ++j) sum += engine::length(third_difference(tr, t, j));
  return 100.0 * sum / (static_cast<double>(tr.frames - 3) * tr.joints * height);
}

JitterSplit jitter_split(const PositionTrack& tr, double height) {
  JitterSplit out;
  if (tr.frames < 4 || tr.joints == 0) return out;
  double root = 0, relative = 0;
  for (int t = 0; t + 3 < tr.frames; ++t) {
    const Vec3 r = third_difference(tr, t, 0);
    root += engine::length(r);
    for (int j = 0; j < tr.joints; ++j) relative += engine::length(third_difference(tr, t, j) - r);
  }
  const double frames = static_cast<double>(tr.frames - 3);
  out.root = 100.0 * root / (frames * height);
  out.root_relative = 100.0 * relative / (frames * tr.joints * height);
  return out;
}

double contact_consistency(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  P2M_CHECK(a.size() == b.size(), "contact labels of both sides need the same frames and feet count");
  if (a.empty()) return 1.0;
  size_t agree = 0;
  for (size_t i = 0; i < a.size(); ++i) agree += (a[i] != 0) == (b[i] != 0) ? 1 : 0;
  return static_cast<double>(agree) / static_cast<double>(a.size());
}

double foot_sliding(const PositionTrack& tr, const std::vector<int>& feet, const std::vector<unsigned char>& labels,
                    double height, int up_axis) {
  const size_t k = feet.size();
  P2M_CHECK(labels.size() == static_cast<size_t>(tr.frames) * k, "one label per frame and foot");
  double sum = 0;
  size_t n = 0;
  for (int t = 1; t < tr.frames; ++t)
    for (size_t i = 0; i < k; ++i) {
      if (!labels[static_cast<size_t>(t) * k + i]) continue;
      Vec3 d = tr.at(t, feet[i]) - tr.at(t - 1, feet[i]);
      d[up_axis] = 0;
      sum += engine::length(d);
      ++n;
    }
  return n == 0 ? 0.0 : 100.0 * sum / (static_cast<double>(n) * height);
}

namespace {

// Per frame, the lowest foot's height (`up_axis` component).
std::vector<double> lowest_foot_heights(const PositionTrack& tr, const std::vector<int>& feet, int up_axis) {
  std::vector<double> lowest(static_cast<size_t>(tr.frames), std::numeric_limits<double>::infinity());
  for (int t = 0; t < tr.frames; ++t)
    for (int f : feet) lowest[static_cast<size_t>(t)] = std::min(lowest[static_cast<size_t>(t)], tr.at(t, f)[up_axis]);
  return lowest;
}

}  // namespace

double ground_height(const PositionTrack& tr, const std::vector<int>& feet, int up_axis) {
  if (tr.frames == 0 || feet.empty()) return 0.0;
  std::vector<double> lowest = lowest_foot_heights(tr, feet, up_axis);
  const size_t mid = lowest.size() / 2;
  std::nth_element(lowest.begin(), lowest.begin() + static_cast<std::ptrdiff_t>(mid), lowest.end());
  if (lowest.size() % 2 == 1) return lowest[mid];
  const double upper = lowest[mid];
  return 0.5 * (upper + *std::max_element(lowest.begin(), lowest.begin() + static_cast<std::ptrdiff_t>(mid)));
}

std::vector<double> foot_soles(const PositionTrack& tr, const std::vector<int>& feet, int up_axis) {
  std::vector<double> soles(feet.size(), 0.0);
  if (tr.frames == 0) return soles;
  const std::vector<double> lowest = lowest_foot_heights(tr, feet, up_axis);
  for (size_t i = 0; i < feet.size(); ++i) {
    std::vector<double> above(static_cast<size_t>(tr.frames));
    for (int t = 0; t < tr.frames; ++t) above[static_cast<size_t>(t)] = tr.at(t, feet[i])[up_axis] - lowest[static_cast<size_t>(t)];
    const size_t q = above.size() / 4;
    std::nth_element(above.begin(), above.begin() + static_cast<std::ptrdiff_t>(q), above.end());
    soles[i] = above[q];
  }
  return soles;
}

GroundMetrics ground_metrics(const PositionTrack& tr, const std::vector<int>& feet,
                             const std::vector<unsigned char>& labels, const std::vector<double>& foot_grounds,
                             double height, int up_axis, double tolerance) {
  const size_t k = feet.size();
  P2M_CHECK(labels.size() == static_cast<size_t>(tr.frames) * k, "one label per frame and foot");
  P2M_CHECK(foot_grounds.size() == k, "one ground per foot");
  GroundMetrics g;
  if (tr.frames == 0 || k == 0 || !(height > 0)) return g;
  double sum = 0;
  int below = 0;
  for (int t = 0; t < tr.frames; ++t) {
    bool under = false;
    for (size_t i = 0; i < k; ++i) {
      const double h = (tr.at(t, feet[i])[up_axis] - foot_grounds[i]) / height;
      if (h < -tolerance) under = true;
      if (!labels[static_cast<size_t>(t) * k + i]) continue;
      sum += std::fabs(h);
      ++g.contact_entries;
    }
    below += under ? 1 : 0;
  }
  g.contact_height = g.contact_entries ? sum / g.contact_entries : 0.0;
  g.penetration = static_cast<double>(below) / tr.frames;
  g.source_contact = static_cast<double>(g.contact_entries) / (static_cast<double>(tr.frames) * k);
  return g;
}

double share_below(const PositionTrack& tr, const std::vector<JointsAbove>& groups, double height, int up_axis,
                   double tolerance) {
  if (tr.frames == 0 || !(height > 0)) return 0;
  int below = 0;
  for (int t = 0; t < tr.frames; ++t) {
    bool under = false;
    for (const JointsAbove& g : groups)
      for (size_t i = 0; i < g.joints.size() && !under; ++i)
        under = (tr.at(t, g.joints[i])[up_axis] - g.floor) / height < -tolerance;
    below += under ? 1 : 0;
  }
  return static_cast<double>(below) / tr.frames;
}

std::vector<int> joints_not_below_feet(const engine::Skeleton& sk, const std::vector<int>& feet) {
  const std::vector<unsigned char> below = engine::joints_below(sk, feet);
  std::vector<int> out;
  for (int j = 0; j < sk.joint_count(); ++j)
    if (!below[j]) out.push_back(j);
  return out;
}

PoseSet root_relative_poses(const engine::Skeleton& sk, const engine::Motion& m, double height) {
  PoseSet s;
  s.count = m.frame_count();
  s.joints = sk.joint_count() - 1;
  s.p.reserve(static_cast<size_t>(s.count) * s.joints);
  for (int f = 0; f < m.frame_count(); ++f) {
    const engine::WorldPose w = engine::world_pose(sk, m, f);
    const engine::Quat inv = engine::conjugate(w.rotations[0]);
    for (int j = 1; j < sk.joint_count(); ++j)
      s.p.push_back(engine::rotate(inv, w.positions[j] - w.positions[0]) / height);
  }
  return s;
}

PoseSet concat(const std::vector<PoseSet>& sets) {
  PoseSet out;
  for (const auto& s : sets) {
    P2M_CHECK(out.count == 0 || s.joints == out.joints, "pose sets of one skeleton");
    out.joints = s.joints;
    out.count += s.count;
    out.p.insert(out.p.end(), s.p.begin(), s.p.end());
  }
  return out;
}

std::vector<double> nearest_distances(const PoseSet& q, const PoseSet& set) {
  P2M_CHECK(q.joints == set.joints, "poses of one skeleton");
  const int jn = q.joints;
  std::vector<double> out(static_cast<size_t>(q.count), std::numeric_limits<double>::infinity());
  if (jn == 0) {
    std::fill(out.begin(), out.end(), 0.0);
    return out;
  }
  for (int a = 0; a < q.count; ++a) {
    const Vec3* pa = q.p.data() + static_cast<size_t>(a) * jn;
    double best_sum = std::numeric_limits<double>::infinity();  // best distance x J
    for (int b = 0; b < set.count && best_sum > 0; ++b) {
      const Vec3* pb = set.p.data() + static_cast<size_t>(b) * jn;
      double s = 0;
      int j = 0;
      for (; j < jn && s < best_sum; ++j) s += engine::length(pa[j] - pb[j]);
      if (j == jn && s < best_sum) best_sum = s;
    }
    out[a] = best_sum / jn;
  }
  return out;
}

PrecisionRecall precision_recall(const PoseSet& retargeted, const PoseSet& training,
                                 const std::vector<double>& epsilons) {
  const auto to_train = nearest_distances(retargeted, training);
  const auto to_retargeted = nearest_distances(training, retargeted);
  const auto share_below = [](const std::vector<double>& d, double eps) {
    if (d.empty()) return 0.0;
    const auto n = std::count_if(d.begin(), d.end(), [eps](double x) { return x < eps; });
    return static_cast<double>(n) / static_cast<double>(d.size());
  };
  PrecisionRecall pr;
  pr.epsilons = epsilons;
  for (double e : epsilons) {
    pr.precision.push_back(share_below(to_train, e));
    pr.recall.push_back(share_below(to_retargeted, e));
  }
  return pr;
}

double joint_angle_error_deg(const engine::Motion& pred, const engine::Motion& truth) {
  P2M_CHECK(pred.frame_count() == truth.frame_count() && pred.joint_count() == truth.joint_count(),
            "pass two motions of one skeleton with equal frame counts");
  const size_t n = static_cast<size_t>(pred.frame_count()) * pred.joint_count();
  if (n == 0) return 0;
  double sum = 0;
  for (int f = 0; f < pred.frame_count(); ++f)
    for (int j = 0; j < pred.joint_count(); ++j)
      sum += engine::angle_between_rad(pred.rotation(f, j), truth.rotation(f, j));
  return engine::rad_to_deg(sum / static_cast<double>(n));
}

double root_relative_position_error(const engine::Skeleton& sk, const engine::Motion& pred,
                                    const engine::Motion& truth, double height) {
  P2M_CHECK(pred.frame_count() == truth.frame_count(), "pass two motions with equal frame counts");
  // root_relative_poses already divides by H, so squared distances come out / H^2.
  const PoseSet a = root_relative_poses(sk, pred, height), b = root_relative_poses(sk, truth, height);
  if (a.p.empty()) return 0;
  double sum = 0;
  for (size_t i = 0; i < a.p.size(); ++i) sum += engine::dot(a.p[i] - b.p[i], a.p[i] - b.p[i]);
  return 1000.0 * sum / static_cast<double>(a.p.size());
}

double global_position_error(const engine::Skeleton& sk, const engine::Motion& pred, const engine::Motion& truth,
                             double height) {
  P2M_CHECK(pred.frame_count() == truth.frame_count(), "pass two motions with equal frame counts");
  const auto a = engine::clip_world_positions(sk, pred), b = engine::clip_world_positions(sk, truth);
  if (a.empty()) return 0;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += engine::dot(a[i] - b[i], a[i] - b[i]);
  return 1000.0 * sum / (static_cast<double>(a.size()) * height * height);
}

}  // namespace p2m::retarget

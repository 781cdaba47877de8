// Leg IK: the analytic two-bone solve, FABRIK for longer chains, and the write-back to local rotations.
#include "engine/leg_ik.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace p2m::engine {
namespace {

bool is_ancestor(const Skeleton& sk, int ancestor, int joint) {
  for (int j = sk.parent(joint); j >= 0; j = sk.parent(j))
    if (j == ancestor) return true;
  return false;
}

// The local rotations of the joints strictly between `ancestor` and `joint`, composed top down: what takes
// the ancestor's world frame to the joint's parent's (identity when the ancestor is the parent).
Quat between_rotation(const Skeleton& sk, int ancestor, int joint, std::span<const Quat> local) {
  Quat r{};
  for (int j = sk.parent(joint); j != ancestor; j = sk.parent(j)) r = local[j] * r;
  return r;
}

// How much a unit bend hint counts against the input's own bend axis |(b - a) x (c - b)| = l1 l2 sin(knee):
// the input's axis wins once its knee bends more than about 6 degrees.
constexpr double kBendHintWeight = 0.1;

// Any unit vector perpendicular to the unit vector `a`.
Vec3 any_perpendicular(Vec3 a) {
  const Vec3 helper = std::abs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalize(cross(a, helper));
}

double chain_length(std::span<const Vec3> p) {
  double total = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) total += length(p[i + 1] - p[i]);
  return total;
}

// The direction from the root to the target; when they coincide, the input chain's own direction.
Vec3 reach_direction(std::span<const Vec3> p, Vec3 target, Vec3 hint) {
  Vec3 d = normalize(target - p[0]);
  if (length(d) > 0) return d;
  d = normalize(p.back() - p[0]);
  if (length(d) > 0) return d;
  d = normalize(hint);
  return length(d) > 0 ? d : Vec3{0, 1, 0};
}

LegIkReport solve_one_bone(const LegIkJob& job) {
  const Vec3 a = job.positions[0];
  const double l = length(job.positions[1] - a);
  const Vec3 dir = reach_direction(job.positions, job.target, job.bend_hint);
  job.solved_positions[0] = a;
  job.solved_positions[1] = a + dir * l;
  return {length(job.solved_positions[1] - job.target), 0, length(job.target - a) <= l * (1 + 1e-12)};
}

// The law of cosines in the plane through the root and the target that the knee's bend axis is normal
// to: the knee goes to the side (target - root) x axis, as it sits in the input. The axis is the input's
// own, (knee - root) x (end - knee), plus the weighted hint, so a nearly straight input (no reliable axis of
// its own) takes the hint without a jump. It never depends on how far the target lies from the input
// foot, so a target behind the leg does not flip the knee.
LegIkReport solve_two_bones(const LegIkJob& job) {
  const Vec3 a = job.positions[0], b = job.positions[1], c = job.positions[2];
  const double l1 = length(b - a), l2 = length(c - b), reach = l1 + l2;
  const Vec3 dir = reach_direction(job.positions, job.target, job.bend_hint);
  const Vec3 axis = cross(b - a, c - b) + normalize(job.bend_hint) * (kBendHintWeight * l1 * l2);
  Vec3 side = normalize(cross(dir, axis));
  if (length(side) == 0) side = any_perpendicular(dir);
  const double d = length(job.target - a);
  const double lo = std::abs(l1 - l2);
  const double dc = std::clamp(d, lo, reach);
  LegIkReport report;
  report.reachable = d <= reach * (1 + 1e-12) && d >= lo * (1 - 1e-12);
  job.solved_positions[0] = a;
  if (dc <= 1e-12 * reach) {  // equal bones folded onto the root
    job.solved_positions[1] = a + side * l1;
    job.solved_positions[2] = a;
  } else {
    const double cos_a = std::clamp((l1 * l1 + dc * dc - l2 * l2) / (2 * l1 * dc), -1.0, 1.0);
    const double sin_a = std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
    job.solved_positions[1] = a + (dir * cos_a + side * sin_a) * l1;
    job.solved_positions[2] = a + dir * dc;
  }
  report.distance = length(job.solved_positions[2] - job.target);
  return report;
}

// FABRIK (Aristidou and Lasenby 2011): alternate passes pinning the end to the target and the root back in
// place, each bone re-laid at its own length along the line to its neighbour.
LegIkReport solve_fabrik(const LegIkJob& job) {
  const size_t n = job.positions.size();
  std::span<Vec3> p = job.solved_positions;
  std::copy(job.positions.begin(), job.positions.end(), p.begin());
  std::vector<double> len(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) len[i] = length(job.positions[i + 1] - job.positions[i]);
  const double total = chain_length(job.positions);
  const Vec3 root = job.positions[0];
  LegIkReport report;
  if (length(job.target - root) >= total) {
    const Vec3 dir = reach_direction(job.positions, job.target, job.bend_hint);
    for (size_t i = 0; i + 1 < n; ++i) p[i + 1] = p[i] + dir * len[i];
    report.reachable = length(job.target - root) <= total * (1 + 1e-12);
    report.distance = length(p[n - 1] - job.target);
    return report;
  }
  // A bone whose two ends meet keeps its input direction rather than a zero vector.
  auto toward = [&](Vec3 from, Vec3 to, size_t bone) {
    const Vec3 d = normalize(to - from);
    return length(d) > 0 ? d : normalize(job.positions[bone + 1] - job.positions[bone]);
  };
  const double tol = job.tolerance * total;
  report.distance = length(p[n - 1] - job.target);
  while (report.distance > tol && report.iterations < job.iterations) {
    p[n - 1] = job.target;
    for (size_t i = n - 1; i-- > 0;) p[i] = p[i + 1] - toward(p[i], p[i + 1], i) * len[i];
    p[0] = root;
    for (size_t i = 0; i + 1 < n; ++i) p[i + 1] = p[i] + toward(p[i], p[i + 1], i) * len[i];
    ++report.iterations;
    report.distance = length(p[n - 1] - job.target);
  }
  return report;
}

}  // namespace

Quat rotation_between(Vec3 from, Vec3 to) {
  const Vec3 a = normalize(from), b = normalize(to);
  if (length(a) == 0 || length(b) == 0) return Quat{};
  const double c = dot(a, b);
  if (c < -1 + 1e-12) return axis_angle(any_perpendicular(a), kPi);
  const Vec3 x = cross(a, b);
  return normalize(Quat{1 + c, x.x, x.y, x.z});
}

bool LegIkJob::validate() const {
  if (positions.size() < 2 || solved_positions.size() != positions.size()) return false;
  if (!is_finite(target) || !is_finite(bend_hint) || iterations < 0 || !(tolerance >= 0)) return false;
  for (const Vec3& p : positions)
    if (!is_finite(p)) return false;
  return chain_length(positions) > 0;
}

LegIkReport LegIkJob::run() const {
  if (positions.size() == 2) return solve_one_bone(*this);
  if (positions.size() == 3) return solve_two_bones(*this);
  return solve_fabrik(*this);
}

bool LegRotationJob::validate() const {
  if (!skeleton || chain.size() < 2) return false;
  const size_t n = static_cast<size_t>(skeleton->joint_count());
  if (old_positions.size() != chain.size() || new_positions.size() != chain.size()) return false;
  if (world_rotations.size() != n || local_rotations.size() != n) return false;
  for (size_t i = 0; i < chain.size(); ++i) {
    if (chain[i] < 0 || static_cast<size_t>(chain[i]) >= n) return false;
    if (i > 0 && !is_ancestor(*skeleton, chain[i - 1], chain[i])) return false;
  }
  return true;
}

void LegRotationJob::run() const {
  const int top_parent = skeleton->parent(chain[0]);
  Quat parent_new = top_parent < 0 ? Quat{} : world_rotations[top_parent];
  for (size_t i = 0; i + 1 < chain.size(); ++i) {
    const int j = chain[i];
    if (i > 0) parent_new = parent_new * between_rotation(*skeleton, chain[i - 1], j, local_rotations);
    const Vec3 from = old_positions[i + 1] - old_positions[i], to = new_positions[i + 1] - new_positions[i];
    const Quat world_new = normalize(rotation_between(from, to) * world_rotations[j]);
    local_rotations[j] = normalize(conjugate(parent_new) * world_new);
    parent_new = world_new;
  }
}

}  // namespace p2m::engine

// Leg inverse kinematics over plain data: a joint chain (limb root to foot) moved so its end reaches a
// target with every bone length kept, then written back as the chain's local rotations. Two bones are
// solved analytically about the input pose's own knee axis; longer legs (a dog's or a fox's 3-4 bones) by
// FABRIK started from the input pose, so the solution stays near it and keeps its bend.
#pragma once

#include <span>

#include "engine/math.h"
#include "engine/skeleton.h"

namespace p2m::engine {

constexpr int kLegIkIterations = 32;
constexpr double kLegIkTolerance = 1e-6;  // of the chain's length: FABRIK stops when the end is this close

struct LegIkReport {
  double distance = 0;   // |end - target| after the solve
  int iterations = 0;    // FABRIK passes used (0 for the analytic two-bone case)
  bool reachable = true; // false when the target lay beyond the fully extended chain
};

// Positions in, positions out: positions[0] (the limb root) stays; the end goes to the target, or, when the
// target is out of reach, the chain lies straight toward it. Fewer than 3 positions (one bone) only turns
// the bone toward the target.
struct LegIkJob {
  std::span<const Vec3> positions;     // the chain's world positions, limb root first, foot last (>= 2)
  Vec3 target;                         // where the foot should go (world)
  // Two bones: the axis the knee bends about, (knee - root) x (end - knee) direction, for an input too
  // straight to have a reliable one of its own (e.g. the knee's hinge axis from a bent frame). Zero: none.
  Vec3 bend_hint{};
  int iterations = kLegIkIterations;   // FABRIK passes at most
  double tolerance = kLegIkTolerance;  // of the chain's length
  std::span<Vec3> solved_positions;    // out, positions.size()
  bool validate() const;
  LegIkReport run() const;
};

// Writes a solved chain back as rotations: each chain joint but the foot turns by the smallest rotation that
// takes its link (to the next chain joint) from the old direction to the new one (twist about it kept),
// expressed in the local frame of its parent's new world rotation. Each chain joint is an ancestor of the
// next; joints between two keep their local rotations, so a link over them is rigid and keeps its length.
// Bone lengths come from the skeleton, so they stay exact.
struct LegRotationJob {
  const Skeleton* skeleton = nullptr;
  std::span<const int> chain;                // joints, limb root first; each an ancestor of the next
  std::span<const Vec3> old_positions;       // the chain's world positions before the solve
  std::span<const Vec3> new_positions;       // after (LegIkJob::solved_positions)
  std::span<const Quat> world_rotations;     // the frame's world rotations before the solve, one per joint
  std::span<Quat> local_rotations;           // in/out, one per joint: the chain's joints but the foot rewritten
  bool validate() const;
  void run() const;
};

// The smallest rotation taking direction `from` to direction `to` (neither needs unit length).
Quat rotation_between(Vec3 from, Vec3 to);

}  // namespace p2m::engine

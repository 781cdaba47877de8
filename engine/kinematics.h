// Forward kinematics: world positions and rotations of every joint, for a frame or a clip.
// One forward loop over joints, valid because parents come before children.
#pragma once

#include <span>
#include <vector>

#include "engine/motion.h"
#include "engine/skeleton.h"

namespace p2m::engine {

// A job over caller-owned memory (ozz style): fill the inputs, then run(), which validates
// them first. Valid: a skeleton, and every span exactly one entry per joint (the caller sizes
// the outputs; a job never allocates).
struct ForwardKinematicsJob {
  const Skeleton* skeleton = nullptr;
  std::span<const Vec3> local_translations;  // one per joint
  std::span<const Quat> local_rotations;     // one per joint
  std::span<Vec3> world_positions;           // out, one per joint
  std::span<Quat> world_rotations;           // out, one per joint
  bool validate() const;
  // False, and the outputs untouched, when validate() fails; true after writing every output.
  [[nodiscard]] bool run() const;
};

struct WorldPose {
  std::vector<Vec3> positions;
  std::vector<Quat> rotations;
};

WorldPose world_pose(const Skeleton& skeleton, const Motion& motion, int frame);
// World positions of the whole clip, [frame * J + joint].
std::vector<Vec3> clip_world_positions(const Skeleton& skeleton, const Motion& motion);

}  // namespace p2m::engine

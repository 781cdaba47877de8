// Forward kinematics over the parents-first joint order.
#include "engine/kinematics.h"

#include "engine/check.h"

namespace p2m::engine {

bool ForwardKinematicsJob::validate() const {
  if (!skeleton) return false;
  const size_t n = static_cast<size_t>(skeleton->joint_count());
  return local_translations.size() == n && local_rotations.size() == n && world_positions.size() == n &&
         world_rotations.size() == n;
}

bool ForwardKinematicsJob::run() const {
  if (!validate()) return false;
  const int n = skeleton->joint_count();
  for (int j = 0; j < n; ++j) {
    const int p = skeleton->parent(j);
    if (p < 0) {
      world_positions[j] = local_translations[j];
      world_rotations[j] = local_rotations[j];
    } else {
      world_positions[j] = world_positions[p] + rotate(world_rotations[p], local_translations[j]);
      world_rotations[j] = world_rotations[p] * local_rotations[j];
    }
  }
  return true;
}

WorldPose world_pose(const Skeleton& sk, const Motion& m, int frame) {
  P2M_CHECK(m.joint_count() == sk.joint_count() && frame >= 0 && frame < m.frame_count(),
            "pass a motion of this skeleton and a frame index inside it");
  const size_t n = static_cast<size_t>(sk.joint_count());
  WorldPose pose;
  pose.positions.resize(n);
  pose.rotations.resize(n);
  ForwardKinematicsJob job{&sk, {m.frame_translations(frame), n}, {m.frame_rotations(frame), n}, pose.positions,
                           pose.rotations};
  P2M_CHECK(job.run(), "a motion built for this skeleton has one transform per joint and frame");
  return pose;
}

std::vector<Vec3> clip_world_positions(const Skeleton& sk, const Motion& m) {
  P2M_CHECK(m.joint_count() == sk.joint_count(), "pass a motion of this skeleton");
  const size_t n = static_cast<size_t>(sk.joint_count());
  std::vector<Vec3> out(n * static_cast<size_t>(m.frame_count()));
  std::vector<Quat> rot(n);
  for (int f = 0; f < m.frame_count(); ++f) {
    ForwardKinematicsJob job{&sk, {m.frame_translations(f), n}, {m.frame_rotations(f), n},
                             {out.data() + static_cast<size_t>(f) * n, n}, rot};
    P2M_CHECK(job.run(), "a motion built for this skeleton has one transform per joint and frame");
  }
  return out;
}

}  // namespace p2m::engine

// Reduced -> original skeleton: world rotations carried over joint by joint, parents first; the travel
// on the file's root joint.
#include "retarget/retarget_clip.h"

#include "engine/kinematics.h"

namespace p2m::retarget {

engine::Motion expand_to_original(const ReducedSkeleton& reduced, const engine::Skeleton& original,
                                  const engine::Motion& motion) {
  const int n = original.joint_count();
  engine::MotionDesc d;
  d.frame_time_s = motion.frame_time_s();
  d.frame_count = motion.frame_count();
  d.joint_count = n;
  d.local_translations.resize(static_cast<size_t>(d.frame_count) * n);
  d.local_rotations.resize(d.local_translations.size());
  std::vector<engine::Quat> world_rot(n);
  std::vector<engine::Vec3> world_pos(n);
  // Joints folded above the reduced root (Truebones' Hips over Bip01_Pelvis, glTF armature nodes) stay
  // at rest, and the travel goes on the file's own root, where such files keep it: the reduced root's
  // world position minus where its rest chain puts it relative to that root.
  const int kept_root = reduced.original_of[0];
  int file_root = kept_root;
  while (original.parent(file_root) >= 0) file_root = original.parent(file_root);
  // The kept root's rest position relative to the file root, in world axes (zero when they are one joint).
  const engine::WorldPose rest = engine::world_pose(original, engine::Motion::rest_pose(original), 0);
  const engine::Vec3 chain_offset = rest.positions[kept_root] - rest.positions[file_root];
  // The reduced motion is in the canonical frame; the file's own frame is this turn away.
  const engine::Quat to_file = engine::conjugate(reduced.to_canonical());
  for (int f = 0; f < motion.frame_count(); ++f) {
    engine::WorldPose w = engine::world_pose(reduced.skeleton, motion, f);
    for (size_t r = 0; r < w.positions.size(); ++r) {
      w.positions[r] = engine::rotate(to_file, w.positions[r]);
      w.rotations[r] = engine::normalize(to_file * w.rotations[r]);
    }
    for (int j = 0; j < n; ++j) {
      const int p = original.parent(j);
      const engine::Quat parent_rot = p < 0 ? engine::Quat{} : world_rot[p];
      const engine::Vec3 parent_pos = p < 0 ? engine::Vec3{} : world_pos[p];
      const int r = reduced.reduced_of[j];
      engine::Quat local_rot = original.rest_rotation(j);
      engine::Vec3 local_pos = original.rest_offset(j);
      if (j == file_root) local_pos = w.positions[0] - chain_offset;
      if (r >= 0) local_rot = engine::normalize(engine::conjugate(parent_rot) * w.rotations[r]);
      world_rot[j] = engine::normalize(parent_rot * local_rot);
      world_pos[j] = parent_pos + engine::rotate(parent_rot, local_pos);
      const size_t i = static_cast<size_t>(f) * n + j;
      d.local_rotations[i] = local_rot;
      d.local_translations[i] = local_pos;
    }
  }
  auto built = engine::Motion::build(std::move(d), original, "retarget");
  // Finite reduced input gives finite output; a failure here is a programming error (Result's check).
  return std::move(*built);
}

}  // namespace p2m::retarget

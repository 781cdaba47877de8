// Reduced -> original skeleton: world rotations carried over joint by joint, parents first; the travel
// on the file's root joint.
#include "retarget/retarget_clip.h"

#include <algorithm>

#include "engine/kinematics.h"

namespace p2m::retarget {
namespace {

// The turn of q about the unit axis `up` (its twist): a heading when `up` is the file's up axis.
engine::Quat twist_about(engine::Quat q, engine::Vec3 up) {
  const engine::Vec3 axis = up * dot(engine::Vec3{q.x, q.y, q.z}, up);
  const engine::Quat t{q.w, axis.x, axis.y, axis.z};
  return dot(t, t) > 1e-24 ? engine::normalize(t) : engine::Quat{};
}

// A file root that stands on the ground under the body (glTF armature nodes such as the Fox's
// _rootJoint, 41 cm below its hip) rather than at the body (Truebones' Hips over Bip01_Pelvis):
// its rest height is nearer the rest pose's lowest joint than the reduced root's height.
bool is_ground_root(const engine::WorldPose& rest, int file_root, int kept_root, engine::Vec3 up) {
  if (file_root == kept_root) return false;
  double lowest = 1e300;
  for (const engine::Vec3& p : rest.positions) lowest = std::min(lowest, dot(p, up));
  const double root_h = dot(rest.positions[file_root], up) - lowest, body_h = dot(rest.positions[kept_root], up) - lowest;
  return body_h > 0 && root_h < 0.5 * body_h;
}

engine::Vec3 file_up_vector(const ReducedSkeleton& reduced) {
  return reduced.file_up == engine::UpAxis::Y ? engine::Vec3{0, 1, 0} : engine::Vec3{0, 0, 1};
}

int file_root_of(const engine::Skeleton& original, int joint) {
  while (original.parent(joint) >= 0) joint = original.parent(joint);
  return joint;
}

}  // namespace

int body_joint(const ReducedSkeleton& reduced, const engine::Skeleton& original) {
  const int kept_root = reduced.original_of[0], file_root = file_root_of(original, kept_root);
  const engine::WorldPose rest = engine::world_pose(original, engine::Motion::rest_pose(original), 0);
  return is_ground_root(rest, file_root, kept_root, file_up_vector(reduced)) ? kept_root : file_root;
}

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
  // Joints folded above the reduced root stay at rest, and the travel goes on the file's own root,
  // where such files keep it. A root at the body (Truebones' Hips over Bip01_Pelvis) takes the
  // reduced root's world position minus where its rest chain puts it. A root on the ground (a glTF
  // armature node) stays on the ground at its rest height, under the body as in the rest pose and
  // turned with the body's heading only, as the asset's own animations and a game engine's root
  // motion keep it; the reduced root then carries its height and tilt as a translation of its own.
  // (Held at rest instead, the Fox's root swung 6-22 cm below the ground and 27 cm off the body.)
  const int kept_root = reduced.original_of[0];
  const int file_root = file_root_of(original, kept_root);
  // The kept root's rest position relative to the file root, in world axes (zero when they are one joint).
  const engine::WorldPose rest = engine::world_pose(original, engine::Motion::rest_pose(original), 0);
  const engine::Vec3 chain_offset = rest.positions[kept_root] - rest.positions[file_root];
  // The reduced motion is in the canonical frame; the file's own frame is this turn away.
  const engine::Quat to_file = engine::conjugate(reduced.to_canonical());
  const engine::Vec3 up = file_up_vector(reduced);
  const bool ground_root = is_ground_root(rest, file_root, kept_root, up);
  const engine::Vec3 root_from_body_flat = up * dot(chain_offset, up) - chain_offset;  // horizontal, body -> root
  const double root_height = dot(rest.positions[file_root], up);
  const engine::Quat body_rest_inverse = engine::conjugate(rest.rotations[kept_root]);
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
      if (j == file_root && ground_root) {
        const engine::Quat heading = twist_about(engine::normalize(w.rotations[0] * body_rest_inverse), up);
        const engine::Vec3 flat = engine::rotate(heading, root_from_body_flat);
        const engine::Vec3 body = w.positions[0];
        local_pos = body - up * dot(body, up) + flat + up * root_height;
        local_rot = engine::normalize(heading * local_rot);
      } else if (j == file_root) {
        local_pos = w.positions[0] - chain_offset;
      }
      if (j == kept_root && ground_root) local_pos = engine::rotate(engine::conjugate(parent_rot), w.positions[0] - parent_pos);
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

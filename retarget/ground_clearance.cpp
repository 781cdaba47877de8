// Ground clearance, frame by frame: FK, then each joint below the ground lifted by turning its parent.
#include "retarget/ground_clearance.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/check.h"
#include "engine/kinematics.h"
#include "engine/leg_ik.h"

namespace p2m::retarget {
namespace {

using engine::Quat;
using engine::Vec3;

Status fail(const std::string& what, const std::string& expected = {}, const std::string& found = {}) {
  return Status::error(format_error("ground clearance", 0, what, expected, found));
}

Vec3 horizontal(Vec3 v, int up) {
  v[up] = 0;
  return v;
}

// Where a bone from `from` of `length` points when its end sits `rise` above `from` (rise <= length),
// heading along the ground as `heading` does.
Vec3 lifted_bone(Vec3 heading, double rise, double length, int up) {
  Vec3 out = engine::normalize(heading) * std::sqrt(std::max(0.0, length * length - rise * rise));
  out[up] = rise;
  return out;
}

}  // namespace

Status GroundClearanceInput::validate() const {
  if (!skeleton || !motion) return fail("no skeleton or motion given");
  const int joints = skeleton->joint_count();
  if (motion->joint_count() != joints)
    return fail("the motion does not fit the skeleton", std::to_string(joints) + " joints",
                std::to_string(motion->joint_count()));
  if (!std::isfinite(ground_height)) return fail("bad ground height", "a finite number", std::to_string(ground_height));
  for (int f : feet)
    if (f < 0 || f >= joints) return fail("foot joint index out of range", "0.." + std::to_string(joints - 1), std::to_string(f));
  return Status::ok();
}

std::vector<unsigned char> turnable_joints(const engine::Skeleton& sk, const std::vector<int>& feet) {
  const std::vector<unsigned char> carrying = engine::joints_and_ancestors(sk, feet), below = engine::joints_below(sk, feet);
  std::vector<unsigned char> out(static_cast<size_t>(sk.joint_count()), 0);
  for (int j = 0; j < sk.joint_count(); ++j) out[j] = (sk.parent(j) >= 0 && !carrying[j] && !below[j]) ? 1 : 0;
  return out;
}

Result<engine::Motion> clear_ground(const GroundClearanceInput& in) {
  if (auto s = in.validate(); !s) return s;
  const engine::Skeleton& sk = *in.skeleton;
  const int n = sk.joint_count();
  const int up = engine::up_index(in.up);
  const std::vector<unsigned char> turnable = turnable_joints(sk, in.feet);
  const double ground = in.ground_height;
  engine::MotionDesc desc = in.motion->desc();
  std::vector<Vec3> wp(static_cast<size_t>(n));
  std::vector<Quat> wr(static_cast<size_t>(n));
  for (int t = 0; t < desc.frame_count; ++t) {
    const size_t base = static_cast<size_t>(t) * static_cast<size_t>(n);
    const std::span<const Vec3> lt(desc.local_translations.data() + base, static_cast<size_t>(n));
    const std::span<Quat> lr(desc.local_rotations.data() + base, static_cast<size_t>(n));
    engine::ForwardKinematicsJob fk{&sk, lt, lr, wp, wr};
    P2M_CHECK(fk.run(), "clear_ground sizes its FK buffers from the validated skeleton");
    for (int j = 0; j < n; ++j) {
      const int p = sk.parent(j);
      if (p < 0 || !turnable[p] || wp[j][up] >= ground) continue;
      const Vec3 bone = wp[j] - wp[p];
      const double len = engine::length(bone);
      if (len <= 0) continue;
      // A bone hanging straight down keeps the heading of the bone above it, else any along the ground.
      Vec3 heading = horizontal(bone, up);
      if (engine::length(heading) < 1e-6 * len) heading = horizontal(wp[p] - wp[sk.parent(p)], up);
      if (engine::length(heading) < 1e-6 * len) heading = {1, 0, 0};  // x lies along the ground, Y- or Z-up
      const double rise = std::min(ground - wp[p][up], len);
      const Quat turn = engine::rotation_between(bone, lifted_bone(heading, rise, len, up));
      const Quat world = engine::normalize(turn * wr[p]);
      lr[p] = engine::normalize(engine::conjugate(wr[sk.parent(p)]) * world);
      P2M_CHECK(fk.run(), "clear_ground sizes its FK buffers from the validated skeleton");
    }
  }
  return engine::Motion::build(std::move(desc), sk, "ground clearance");
}

}  // namespace p2m::retarget

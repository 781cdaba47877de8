// The end-effector offset loss measures each side from its mean standing pose (dataset.h
// standing_end_effectors). MANN's rest pose is the dog lying flat with its legs forward, while the
// Fox's bind pose stands: measured from rest poses, "stand like the dog" asked the Fox to fold flat.
#include <doctest/doctest.h>

#include <cmath>

#include "clip_loading.h"
#include "engine/kinematics.h"
#include "retarget/dataset.h"
#include "retarget/pairing.h"

using namespace p2m;
using namespace p2m::retarget;

TEST_CASE("the standing reference of a side is its standing pose in the body frame, whatever its heading") {
  const engine::Clip dog = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const engine::Clip fox = test::load_shared_clip("gltf/Fox.glb");
  auto p = pair_skeletons(dog.skeleton, dog.motion, fox.skeleton, fox.motion);
  REQUIRE_MESSAGE(p, p.message());
  const SidePairing& side = p->source;
  const engine::Skeleton& sk = side.reduced.skeleton;
  const engine::Motion m = reduce_and_resample(side.reduced, dog.skeleton, dog.motion, 0);
  const RootAnchor anchor{1, 0.0, engine::normalize(engine::Quat{0.95, 0.05, 0.25, -0.1})};

  // By hand on one frame: with R_root = C the slot's rotation is the identity, so each end-effector sits
  // at the root's rest offset plus its world offset from the root.
  engine::MotionDesc one = m.desc();
  one.frame_count = 1;
  one.local_translations.resize(static_cast<size_t>(one.joint_count));
  one.local_rotations.resize(one.local_translations.size());
  one.local_rotations[0] = anchor.frame;
  auto single = engine::Motion::build(one, sk);
  REQUIRE(single);
  const std::vector<float> ref = standing_end_effectors(side, {*single}, anchor);
  const engine::WorldPose w = engine::world_pose(sk, *single, 0);
  REQUIRE(ref.size() == 3 * side.end_effectors.size());
  for (size_t e = 0; e < side.end_effectors.size(); ++e)
    for (int a = 0; a < 3; ++a)
      CHECK(ref[3 * e + a] == doctest::Approx(sk.rest_offset(0)[a] + w.positions[side.end_effectors[e]][a] -
                                              w.positions[0][a]).scale(side.height).epsilon(1e-5));

  // The clip's heading does not count.
  const std::vector<float> a = standing_end_effectors(side, {m}, anchor);
  const std::vector<float> b = standing_end_effectors(side, {test::turned_about_up(sk, m, 2.0)}, anchor);
  double worst = 0;
  for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, double(std::abs(a[k] - b[k])));
  CHECK(worst < 1e-3 * side.height);

  // With the side's own body frame the feet stand below the root by most of the leg; the rest pose
  // (MANN's: lying flat) has them level with the root.
  int head = -1;
  for (size_t i = 0; i < p->ee_roles.size(); ++i)
    if (p->ee_roles[i] == Role::kHead) head = side.end_effectors[i];
  const RootAnchor own{1, 0.0, body_frame(sk, {m}, head, 1)};
  const std::vector<float> standing = standing_end_effectors(side, {m}, own);
  const std::vector<float> rest = domain_info(side, compute_stats({motion_features(sk, m, 30, true, own)}), own)
                                      .reference_positions;
  const double root_y = sk.rest_offset(0)[1];
  for (size_t e = 0; e < p->foot_roles.size(); ++e) {  // feet come first in the end-effector order
    CAPTURE(e);
    const engine::Vec3 s{standing[3 * e], standing[3 * e + 1], standing[3 * e + 2]};
    const engine::Vec3 r{rest[3 * e], rest[3 * e + 1], rest[3 * e + 2]};
    CHECK(root_y - s.y > 0.6 * side.leg_length);
    CHECK(engine::length(s - r) > 0.5 * side.leg_length);
  }
}

// Automatic pairing of the MANN dog with real targets, and a clear failure for the crab.
#include <doctest/doctest.h>

#include <algorithm>

#include "clip_loading.h"
#include "engine/kinematics.h"
#include "retarget/pairing.h"
#include "retarget/topology.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

struct Loaded {
  engine::Clip dog, other;
};

Result<Pairing> pair_with_dog(const std::string& rel, const Loaded& l, const PairingOptions& o = {}) {
  return pair_skeletons(l.dog.skeleton, l.dog.motion, l.other.skeleton, l.other.motion, o, "dog", rel);
}

Loaded load(const std::string& rel) {
  return {test::load_shared_clip("dog/D1_010_KAN01_002.bvh"), test::load_shared_clip(rel)};
}

bool has_role(const SidePairing& s, Role r) {
  return std::any_of(s.chains.begin(), s.chains.end(), [r](const RoleChain& c) { return c.role == r; });
}

const RoleChain& chain(const SidePairing& s, Role r) {
  for (const auto& c : s.chains)
    if (c.role == r) return c;
  FAIL("no chain with role " << role_name(r));
  return s.chains.front();
}

std::string ee_name(const SidePairing& s, Role r) { return s.reduced.skeleton.name(chain(s, r).joints.back()); }

bool dropped(const SidePairing& s, const std::string& name) {
  return std::find(s.dropped.begin(), s.dropped.end(), name) != s.dropped.end();
}

}  // namespace

TEST_CASE("dog pairs with the Fox: 4 feet, a tail, the same pooled slots") {
  const Loaded l = load("gltf/Fox.glb");
  auto p = pair_with_dog("Fox.glb", l);
  REQUIRE_MESSAGE(p, p.message());
  INFO(p->description);
  CHECK(p->foot_roles.size() == 4);
  CHECK(p->target.feet.size() == 4);
  CHECK(has_role(p->target, Role::kTail));
  CHECK(ee_name(p->target, Role::kHindLeft) == "b_LeftFoot02_018");
  CHECK(ee_name(p->target, Role::kFrontRight) == "b_RightHand_08");
  CHECK(ee_name(p->target, Role::kHead) == "b_Head_05");
  CHECK(p->target.reduced.skeleton.name(0) == "b_Hip_01");  // armature roots folded into the root
  CHECK(p->final_slots == 9);
}

TEST_CASE("the dog pairs with itself keeping every joint in file order") {
  const Loaded l = load("dog/D1_010_KAN01_002.bvh");
  auto p = pair_with_dog("dog", l);
  REQUIRE_MESSAGE(p, p.message());
  INFO(p->description);
  CHECK(p->source.dropped.empty());
  for (int j = 0; j < l.dog.skeleton.joint_count(); ++j) CHECK(p->source.reduced.original_of[j] == j);
  CHECK(ee_name(p->source, Role::kHindLeft) == "LeftFoot_End");
  CHECK(ee_name(p->source, Role::kFrontLeft) == "LeftHand_End");
  CHECK(ee_name(p->source, Role::kHead) == "Head_End");
  CHECK(ee_name(p->source, Role::kTail) == "Tail1_End");
  CHECK(p->final_slots == 9);
}

TEST_CASE("dog pairs with the Truebones elephant: face joints dropped, trunk gone, tail kept") {
  const Loaded l = load("zoo/ganimator_Elephant_idle1.bvh");
  auto p = pair_with_dog("elephant", l);
  REQUIRE_MESSAGE(p, p.message());
  INFO(p->description);
  CHECK(p->foot_roles.size() == 4);
  CHECK(ee_name(p->target, Role::kHead) == "Bip01_Head");
  CHECK(dropped(p->target, "BN_Ear_L_01"));
  CHECK(dropped(p->target, "BN_Nose_01"));
  CHECK(has_role(p->target, Role::kTail));
  CHECK(chain(p->target, Role::kFrontLeft).joints.size() >= 4);
  CHECK(p->final_slots == 9);
}

TEST_CASE("dog pairs with the Truebones chicken: toes dropped, wings as front limbs") {
  const Loaded l = load("zoo/truebones_Chicken_Walk.bvh");
  auto p = pair_with_dog("chicken", l);
  REQUIRE_MESSAGE(p, p.message());
  INFO(p->description);
  CHECK(p->foot_roles.size() == 2);  // the chicken stands on two feet
  CHECK(ee_name(p->target, Role::kHindLeft) == "Bip01_L_Foot");
  CHECK(ee_name(p->target, Role::kHindRight) == "Bip01_R_Foot");
  CHECK(dropped(p->target, "Bip01_L_Toe0"));
  CHECK(ee_name(p->target, Role::kFrontLeft).find("Finger_L") != std::string::npos);
  CHECK(ee_name(p->target, Role::kFrontRight).find("Finger_R") != std::string::npos);
  CHECK(has_role(p->target, Role::kTail));
  CHECK(p->final_slots == 9);
}

TEST_CASE("dog pairs with CesiumMan: arms as front limbs, the dog's tail dropped") {
  const Loaded l = load("gltf/CesiumMan.glb");
  auto p = pair_with_dog("CesiumMan", l);
  REQUIRE_MESSAGE(p, p.message());
  INFO(p->description);
  CHECK(p->foot_roles.size() == 2);
  CHECK_FALSE(has_role(p->target, Role::kTail));
  CHECK_FALSE(has_role(p->source, Role::kTail));
  CHECK(dropped(p->source, "Tail"));
  CHECK(ee_name(p->target, Role::kFrontLeft).find("arm_joint_L") != std::string::npos);
  CHECK(ee_name(p->target, Role::kHindLeft).find("leg_joint_L") != std::string::npos);
  CHECK(p->final_slots == 8);
}

TEST_CASE("dog and crab do not pair, and the message names the chains") {
  const Loaded l = load("zoo/ganimator_Crab-dance-long.bvh");
  auto p = pair_with_dog("crab", l);
  REQUIRE_MESSAGE(!p, p->description);
  CHECK(p.message().find("no pairing: the chains differ") != std::string::npos);
  CHECK(p.message().find("DEF_BN_Leg_L_11") != std::string::npos);
}

TEST_CASE("a reduced skeleton's motion keeps the kept joints' world positions") {
  const Loaded l = load("gltf/Fox.glb");
  auto p = pair_with_dog("Fox.glb", l);
  REQUIRE(p);
  const ReducedSkeleton& red = p->target.reduced;
  const engine::Motion m = reduce_motion(red, l.other.skeleton, l.other.motion);
  REQUIRE(m.frame_count() == l.other.motion.frame_count());
  const auto full = engine::clip_world_positions(l.other.skeleton, l.other.motion);
  const auto cut = engine::clip_world_positions(red.skeleton, m);
  const int n = l.other.skeleton.joint_count(), rn = red.skeleton.joint_count();
  double worst = 0;
  for (int f = 0; f < m.frame_count(); ++f)
    for (int r = 0; r < rn; ++r)
      worst = std::max(worst, engine::length(cut[f * rn + r] - full[f * n + red.original_of[r]]));
  CHECK(worst < 1e-6 * p->target.height);
}

TEST_CASE("chain lengths h and height H follow docs/method.md §2 on the dog, by hand") {
  const Loaded l = load("dog/D1_010_KAN01_002.bvh");
  auto p = pair_with_dog("dog", l);
  REQUIRE(p);
  // Hind-left foot site: LeftUpLeg (5.98425, -7.666, 4.78879) + LeftLeg 16 + LeftFoot 18; the
  // site's own offset and the root's do not count.
  const double up_leg = std::sqrt(5.98425 * 5.98425 + 7.666 * 7.666 + 4.78879 * 4.78879);
  REQUIRE(p->ee_roles[0] == Role::kHindLeft);
  CHECK(p->source.chain_lengths[0] == doctest::Approx(up_leg + 34.0));
  // Head site: Spine 0 + Spine1 19 + Neck |(22.5, 0.6, 0)| + Head |(14, 0.0308777, 0)|.
  const double head = 19.0 + std::sqrt(22.5 * 22.5 + 0.36) + std::sqrt(14.0 * 14.0 + 0.0308777 * 0.0308777);
  // H is the side's own (engine::analyze_side): the shorter hind leg, not the front leg that runs
  // along the spine, plus the head; the right hip (5.98425, -7.66598, -4.78879) is the shorter.
  const double hind = std::sqrt(5.98425 * 5.98425 + 7.66598 * 7.66598 + 4.78879 * 4.78879) + 34.0;
  CHECK(p->source.height == doctest::Approx(hind + head));
}

TEST_CASE("drop_joints removes a whole subtree and the pairing follows it") {
  const Loaded l = load("dog/D1_010_KAN01_002.bvh");
  PairingOptions o;
  o.target.drop_joints = {"Tail"};
  auto p = pair_with_dog("dog", l, o);
  REQUIRE_MESSAGE(p, p.message());
  CHECK_FALSE(has_role(p->target, Role::kTail));
  CHECK_FALSE(has_role(p->source, Role::kTail));  // no counterpart: dropped on the source too
  CHECK(p->target.reduced.skeleton.find("Tail1") < 0);
  PairingOptions bad;
  bad.target.drop_joints = {"NoSuchJoint"};
  auto r = pair_with_dog("dog", l, bad);
  REQUIRE_FALSE(r);
  CHECK(r.message().find("NoSuchJoint") != std::string::npos);
}

TEST_CASE("an end-effector override ends the role's chain at the named joint") {
  const Loaded l = load("zoo/truebones_Chicken_Walk.bvh");
  PairingOptions o;
  o.target.ee_map = {{Role::kHead, "Bip01_Neck2"}};
  auto p = pair_with_dog("chicken", l, o);
  REQUIRE_MESSAGE(p, p.message());
  CHECK(ee_name(p->target, Role::kHead) == "Bip01_Neck2");
  CHECK(p->target.reduced.skeleton.find("Bip01_Head") < 0);
}

TEST_CASE("the paired reduced skeletons plan to equal final slots with their chain options") {
  const Loaded l = load("zoo/truebones_Chicken_Walk.bvh");
  auto p = pair_with_dog("chicken", l);
  REQUIRE(p);
  // The chicken's legs hang from the spine: its spine must continue through that branch.
  CHECK_FALSE(p->target.reduced.chain_continues.empty());
  TopologyOptions o;
  o.chain_continues = p->target.reduced.chain_continues;
  auto plan = plan_topology(p->target.reduced.topology_parents(), o);
  REQUIRE(plan);
  CHECK(plan->final_slots == p->final_slots);
}

TEST_CASE("dog pairs with human rigs, left and right kept apart (Mixamo fingers dropped, Xia hips)") {
  for (const std::string rel : {"human/mixamo_Joe_Walk-In-Circle.bvh", "human/xia_normal.bvh"}) {
    const Loaded l = load(rel);
    auto p = pair_with_dog(rel, l);
    REQUIRE_MESSAGE(p, p.message());
    INFO(p->description);
    CHECK(p->final_slots == 8);  // no tail on a human: the dog's is dropped
    CHECK(ee_name(p->target, Role::kHindLeft).find("Left") != std::string::npos);
    CHECK(ee_name(p->target, Role::kFrontRight).find("RightHand") != std::string::npos);
  }
  const Loaded mixamo = load("human/mixamo_Joe_Walk-In-Circle.bvh");
  auto p = pair_with_dog("mixamo", mixamo);
  REQUIRE(p);
  CHECK(dropped(p->target, "mixamorig7:LeftHandIndex1"));
}

// Forward kinematics against a chain computed by hand.
#include <doctest/doctest.h>

#include "engine/kinematics.h"

using namespace p2m::engine;

TEST_CASE("forward kinematics of a three-joint chain matches the hand-computed positions") {
  SkeletonDesc d;
  d.names = {"root", "a", "b"};
  d.parents = {-1, 0, 1};
  d.rest_offsets = {{0, 0, 0}, {0, 2, 0}, {3, 0, 0}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  MotionDesc m;
  m.frame_count = 1;
  m.joint_count = 3;
  // Root at (1,0,0) turned 90 degrees about Z; joint a turned 90 degrees about Z again.
  m.local_translations = {{1, 0, 0}, {0, 2, 0}, {3, 0, 0}};
  m.local_rotations = {axis_angle({0, 0, 1}, kPi / 2), axis_angle({0, 0, 1}, kPi / 2), Quat{}};
  auto mo = Motion::build(m, *sk);
  REQUIRE(mo);
  const WorldPose p = world_pose(*sk, *mo, 0);
  // root (1,0,0); a = root + Rz90 (0,2,0) = (1,0,0) + (-2,0,0) = (-1,0,0);
  // b = a + Rz180 (3,0,0) = (-1,0,0) + (-3,0,0) = (-4,0,0).
  CHECK(length(p.positions[0] - Vec3{1, 0, 0}) < 1e-12);
  CHECK(length(p.positions[1] - Vec3{-1, 0, 0}) < 1e-12);
  CHECK(length(p.positions[2] - Vec3{-4, 0, 0}) < 1e-12);
  CHECK(rad_to_deg(angle_between_rad(p.rotations[2], axis_angle({0, 0, 1}, kPi))) < 1e-6);
}

TEST_CASE("Skeleton::build rejects children before parents and duplicate names") {
  SkeletonDesc d;
  d.names = {"root", "a"};
  d.parents = {-1, 1};
  d.rest_offsets = {{}, {}};
  auto bad = Skeleton::build(d, "x.bvh");
  REQUIRE_FALSE(bad);
  CHECK(bad.message().find("bad parent") != std::string::npos);
  d.parents = {-1, 0};
  d.names = {"root", "root"};
  auto dup = Skeleton::build(d, "x.bvh");
  REQUIRE_FALSE(dup);
  CHECK(dup.message().find("duplicate joint name 'root'") != std::string::npos);
}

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

namespace {

// A two-joint skeleton and buffers of the right size, so each invalid case changes one thing.
struct JobFixture {
  p2m::Result<Skeleton> sk = [] {
    SkeletonDesc d;
    d.names = {"root", "a"};
    d.parents = {-1, 0};
    d.rest_offsets = {{}, {0, 1, 0}};
    return Skeleton::build(d);
  }();
  std::vector<Vec3> translations{{1, 2, 3}, {0, 1, 0}};
  std::vector<Quat> rotations{Quat{}, Quat{}};
  std::vector<Vec3> positions = std::vector<Vec3>(2, Vec3{7, 7, 7});
  std::vector<Quat> world_rotations = std::vector<Quat>(2, Quat{});
  ForwardKinematicsJob job() { return {&*sk, translations, rotations, positions, world_rotations}; }
};

// run() refuses an invalid job and leaves its outputs as they were.
void check_refused(const ForwardKinematicsJob& job, const std::vector<Vec3>& positions) {
  CHECK_FALSE(job.validate());
  CHECK_FALSE(job.run());
  for (const Vec3& p : positions) CHECK(length(p - Vec3{7, 7, 7}) == 0);
}

}  // namespace

TEST_CASE("a complete forward kinematics job validates and runs") {
  JobFixture f;
  REQUIRE(f.sk);
  const ForwardKinematicsJob job = f.job();
  CHECK(job.validate());
  REQUIRE(job.run());
  CHECK(length(f.positions[1] - Vec3{1, 3, 3}) < 1e-12);
}

TEST_CASE("a forward kinematics job without a skeleton is refused") {
  JobFixture f;
  ForwardKinematicsJob job = f.job();
  job.skeleton = nullptr;
  check_refused(job, f.positions);
}

TEST_CASE("a forward kinematics job with a missing or extra input entry is refused") {
  JobFixture f;
  ForwardKinematicsJob job = f.job();
  job.local_translations = job.local_translations.first(1);
  check_refused(job, f.positions);
  job = f.job();
  job.local_rotations = job.local_rotations.first(1);
  check_refused(job, f.positions);
  std::vector<Quat> three(3);
  job = f.job();
  job.local_rotations = three;
  check_refused(job, f.positions);
}

TEST_CASE("a forward kinematics job with undersized or oversized outputs is refused") {
  JobFixture f;
  ForwardKinematicsJob job = f.job();
  job.world_positions = job.world_positions.first(1);
  check_refused(job, f.positions);
  std::vector<Vec3> three(3, Vec3{7, 7, 7});
  job = f.job();
  job.world_positions = three;
  check_refused(job, three);
  job = f.job();
  job.world_rotations = job.world_rotations.first(1);
  check_refused(job, f.positions);
  job = f.job();
  job.world_rotations = {};
  check_refused(job, f.positions);
}

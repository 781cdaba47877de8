// Leg IK against hand-computed triangles, bone lengths, reach and a round trip through FK.
#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "engine/kinematics.h"
#include "engine/leg_ik.h"

using namespace p2m::engine;

namespace {

double dist(Vec3 a, Vec3 b) { return length(a - b); }

std::vector<double> bone_lengths(const std::vector<Vec3>& p) {
  std::vector<double> l;
  for (size_t i = 0; i + 1 < p.size(); ++i) l.push_back(dist(p[i], p[i + 1]));
  return l;
}

LegIkReport solve(const std::vector<Vec3>& in, Vec3 target, std::vector<Vec3>* out, int iterations = kLegIkIterations,
                  double tolerance = kLegIkTolerance) {
  out->assign(in.size(), Vec3{});
  LegIkJob job;
  job.positions = in;
  job.target = target;
  job.iterations = iterations;
  job.tolerance = tolerance;
  job.solved_positions = *out;
  REQUIRE(job.validate());
  return job.run();
}

// A leg of five bones below a pelvis (hip, knee, ankle, toe, toe end) and a bent pose of it.
Skeleton toe_leg() {
  SkeletonDesc d;
  d.names = {"pelvis", "hip", "knee", "ankle", "toe", "toe_end"};
  d.parents = {-1, 0, 1, 2, 3, 4};
  d.rest_offsets = {{0, 5, 0}, {0.5, -0.2, 0}, {0, -2, 0.2}, {0, -1.8, -0.3}, {0, -0.6, 0.3}, {0, -0.1, 0.3}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  return *sk;
}
std::vector<Vec3> rest_translations(const Skeleton& sk) {
  std::vector<Vec3> lt;
  for (int j = 0; j < sk.joint_count(); ++j) lt.push_back(sk.rest_offset(j));
  return lt;
}
std::vector<Quat> bent_pose(double toe_angle) {
  return {axis_angle({0, 1, 0}, 0.4), axis_angle({1, 0, 0}, -0.3), axis_angle({1, 0, 0}, 0.5),
          axis_angle({0, 0, 1}, 0.1), axis_angle({1, 0, 0}, toe_angle), Quat{}};
}

// FK of the pose, the chain's end moved by `offset` through LegIkJob, the result written back by
// LegRotationJob, and FK again.
struct WrittenBack {
  std::vector<int> chain;
  std::vector<Vec3> before, solved;  // the chain's positions before and from the solve
  Vec3 target;
  std::vector<Vec3> world;  // every joint after the write-back
  std::vector<Quat> local;
};
WrittenBack solve_and_write_back(const Skeleton& sk, std::vector<Quat> pose, std::vector<int> chain, Vec3 offset) {
  WrittenBack r;
  r.chain = std::move(chain);
  r.local = std::move(pose);
  const std::vector<Vec3> lt = rest_translations(sk);
  r.world.resize(lt.size());
  std::vector<Quat> wr(lt.size());
  ForwardKinematicsJob fk{&sk, lt, r.local, r.world, wr};
  REQUIRE(fk.validate());
  REQUIRE(fk.run());
  for (int j : r.chain) r.before.push_back(r.world[j]);
  r.solved.resize(r.chain.size());
  r.target = r.before.back() + offset;
  LegIkJob ik;
  ik.positions = r.before;
  ik.target = r.target;
  ik.solved_positions = r.solved;
  REQUIRE(ik.validate());
  CHECK(ik.run().distance < 1e-5);
  LegRotationJob back{&sk, r.chain, r.before, r.solved, wr, r.local};
  REQUIRE(back.validate());
  back.run();
  REQUIRE(fk.run());
  return r;
}

}  // namespace

TEST_CASE("two-bone IK puts the knee where the 3-4-5 triangle says, on the input's side") {
  // Thigh 3, shin 4, input knee bent toward +z; the target 5 below the hip makes a right angle at the knee:
  // cos(hip angle) = (9 + 25 - 16) / 30 = 0.6, so the knee is at 3 * (0.6 down + 0.8 forward).
  const std::vector<Vec3> in = {{0, 0, 0}, {0, -2.4, 1.8}, {0, -6.4, 1.8}};
  std::vector<Vec3> out;
  const LegIkReport r = solve(in, {0, -5, 0}, &out);
  CHECK(r.reachable);
  CHECK(r.iterations == 0);
  CHECK(dist(out[0], {0, 0, 0}) < 1e-12);
  CHECK(dist(out[1], {0, -1.8, 2.4}) < 1e-12);
  CHECK(dist(out[2], {0, -5, 0}) < 1e-12);
  CHECK(r.distance < 1e-12);
}

TEST_CASE("two-bone IK with an unreachable target lies straight toward it") {
  const std::vector<Vec3> in = {{0, 0, 0}, {0, -2.4, 1.8}, {0, -6.4, 1.8}};
  std::vector<Vec3> out;
  const LegIkReport r = solve(in, {0, -10, 0}, &out);
  CHECK_FALSE(r.reachable);
  CHECK(dist(out[1], {0, -3, 0}) < 1e-12);
  CHECK(dist(out[2], {0, -7, 0}) < 1e-12);
  CHECK(r.distance == doctest::Approx(3.0));
}

TEST_CASE("FABRIK on a four-bone leg reaches targets within tolerance and keeps every bone length") {
  const std::vector<Vec3> in = {{0, 0, 0}, {0.1, -1.0, 0.3}, {0.1, -1.8, -0.1}, {0.15, -2.5, 0.1}, {0.15, -2.7, 0.4}};
  const std::vector<double> l0 = bone_lengths(in);
  double total = 0;
  for (double l : l0) total += l;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), r(0.3, 0.95);
  for (int k = 0; k < 200; ++k) {
    const Vec3 dir = normalize(Vec3{u(rng), u(rng) - 1.5, u(rng)});
    const Vec3 target = dir * (r(rng) * total);
    std::vector<Vec3> out;
    const LegIkReport rep = solve(in, target, &out, 200, 1e-5);
    CAPTURE(k);
    CHECK(rep.reachable);
    CHECK(rep.distance <= 1e-5 * total);
    CHECK(dist(out.back(), target) <= 1e-5 * total);
    CHECK(dist(out[0], in[0]) == 0.0);
    const std::vector<double> l = bone_lengths(out);
    for (size_t i = 0; i < l.size(); ++i) CHECK(std::abs(l[i] - l0[i]) < 1e-6);
  }
}

TEST_CASE("FABRIK with an unreachable target lays the chain straight toward it") {
  const std::vector<Vec3> in = {{0, 0, 0}, {0, -1, 0.3}, {0, -2, 0}, {0, -3, 0.2}};
  const std::vector<double> l0 = bone_lengths(in);
  const Vec3 target{4, -4, 0};
  std::vector<Vec3> out;
  const LegIkReport rep = solve(in, target, &out);
  CHECK_FALSE(rep.reachable);
  const Vec3 dir = normalize(target);
  double along = 0;
  for (size_t i = 0; i < l0.size(); ++i) {
    along += l0[i];
    CHECK(dist(out[i + 1], dir * along) < 1e-9);
  }
}

TEST_CASE("LegRotationJob writes the solve back: FK of the new rotations gives the solved positions") {
  const Skeleton leg = toe_leg();
  const WrittenBack r = solve_and_write_back(leg, bent_pose(-0.2), {1, 2, 3, 4, 5}, {0.4, 0.5, -0.3});
  for (size_t i = 0; i < r.chain.size(); ++i) CHECK(dist(r.world[r.chain[i]], r.solved[i]) < 1e-9);
  CHECK(dist(r.world[5], r.target) < 1e-5);
  // The pelvis and the hip position do not move.
  CHECK(dist(r.world[0], {0, 5, 0}) < 1e-12);
  CHECK(dist(r.world[1], r.before[0]) < 1e-12);
}

TEST_CASE("leg IK jobs reject every invalid configuration") {
  const std::vector<Vec3> in = {{0, 0, 0}, {0, -1, 0}, {0, -2, 0}};
  std::vector<Vec3> out(3), short_out(2);
  LegIkJob ok;
  ok.positions = in;
  ok.target = {0, -1, 1};
  ok.solved_positions = out;
  CHECK(ok.validate());
  LegIkJob j = ok;
  j.positions = std::span<const Vec3>(in.data(), 1);
  CHECK_FALSE(j.validate());
  j = ok;
  j.solved_positions = short_out;
  CHECK_FALSE(j.validate());
  j = ok;
  j.target = {0, std::nan(""), 0};
  CHECK_FALSE(j.validate());
  j = ok;
  j.iterations = -1;
  CHECK_FALSE(j.validate());
  const std::vector<Vec3> collapsed = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  j = ok;
  j.positions = collapsed;
  CHECK_FALSE(j.validate());

  SkeletonDesc d;
  d.names = {"a", "b", "c", "d"};
  d.parents = {-1, 0, 1, 0};
  d.rest_offsets = {{}, {0, -1, 0}, {0, -1, 0}, {1, 0, 0}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  std::vector<Quat> wr(4), lr(4), lr_short(3);
  const std::vector<int> chain = {0, 1, 2}, broken = {0, 1, 3}, out_of_range = {1, 2, 9};
  LegRotationJob r{&*sk, chain, in, out, wr, lr};
  CHECK(r.validate());
  LegRotationJob bad = r;
  bad.skeleton = nullptr;
  CHECK_FALSE(bad.validate());
  bad = r;
  bad.chain = broken;
  CHECK_FALSE(bad.validate());
  bad = r;
  bad.chain = out_of_range;
  CHECK_FALSE(bad.validate());
  bad = r;
  bad.local_rotations = lr_short;
  CHECK_FALSE(bad.validate());
  bad = r;
  bad.new_positions = short_out;
  CHECK_FALSE(bad.validate());
}

TEST_CASE("rotation_between turns one direction onto another, opposite ones included") {
  const Vec3 a{1, 2, -0.5}, b{-0.3, 0.2, 1};
  CHECK(dist(rotate(rotation_between(a, b), normalize(a)), normalize(b)) < 1e-12);
  const Vec3 c = -a;
  CHECK(dist(rotate(rotation_between(a, c), normalize(a)), normalize(c)) < 1e-12);
}

TEST_CASE("LegRotationJob over a chain that passes a joint by: that joint keeps its local rotation, the foot lands") {
  const Skeleton leg = toe_leg();
  const std::vector<Quat> pose = bent_pose(-0.7);
  // The toe (4) is not in the chain: the ankle's link runs to the toe's end over it.
  const WrittenBack r = solve_and_write_back(leg, pose, {1, 2, 3, 5}, {0.3, 0.6, -0.2});
  CHECK(r.local[4].w == pose[4].w);
  CHECK(r.local[4].x == pose[4].x);
  for (size_t i = 0; i < r.chain.size(); ++i) CHECK(dist(r.world[r.chain[i]], r.solved[i]) < 1e-9);
  CHECK(dist(r.world[5], r.target) < 1e-5);
  // A chain out of order, or through a joint that is no ancestor, is refused.
  const std::vector<int> reversed = {3, 2, 1}, sideways = {0, 5, 4};
  std::vector<Vec3> three(3);
  std::vector<Quat> wr(6), lr(pose);
  CHECK_FALSE(LegRotationJob{&leg, reversed, three, three, wr, lr}.validate());
  CHECK_FALSE(LegRotationJob{&leg, sideways, three, three, wr, lr}.validate());
}

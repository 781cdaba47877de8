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
  SkeletonDesc d;
  d.names = {"pelvis", "hip", "knee", "ankle", "toe", "toe_end"};
  d.parents = {-1, 0, 1, 2, 3, 4};
  d.rest_offsets = {{0, 5, 0}, {0.5, -0.2, 0}, {0, -2, 0.2}, {0, -1.8, -0.3}, {0, -0.6, 0.3}, {0, -0.1, 0.3}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  const size_t n = 6;
  std::vector<Vec3> lt(d.rest_offsets);
  std::vector<Quat> lr = {axis_angle({0, 1, 0}, 0.4), axis_angle({1, 0, 0}, -0.3), axis_angle({1, 0, 0}, 0.5),
                          axis_angle({0, 0, 1}, 0.1), axis_angle({1, 0, 0}, -0.2), Quat{}};
  std::vector<Vec3> wp(n);
  std::vector<Quat> wr(n);
  ForwardKinematicsJob fk{&*sk, lt, lr, wp, wr};
  REQUIRE(fk.validate());
  REQUIRE(fk.run());
  const std::vector<int> chain = {1, 2, 3, 4, 5};
  std::vector<Vec3> old_p, new_p(chain.size());
  for (int j : chain) old_p.push_back(wp[j]);
  const Vec3 target = old_p.back() + Vec3{0.4, 0.5, -0.3};
  LegIkJob ik;
  ik.positions = old_p;
  ik.target = target;
  ik.solved_positions = new_p;
  REQUIRE(ik.validate());
  const LegIkReport rep = ik.run();
  CHECK(rep.distance < 1e-5);
  LegRotationJob back{&*sk, chain, old_p, new_p, wr, lr};
  REQUIRE(back.validate());
  back.run();
  REQUIRE(fk.run());
  for (size_t i = 0; i < chain.size(); ++i) CHECK(dist(wp[chain[i]], new_p[i]) < 1e-9);
  CHECK(dist(wp[5], target) < 1e-5);
  // The pelvis and the hip position do not move.
  CHECK(dist(wp[0], {0, 5, 0}) < 1e-12);
  CHECK(dist(wp[1], old_p[0]) < 1e-12);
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
  SkeletonDesc d;
  d.names = {"pelvis", "hip", "knee", "ankle", "toe", "toe_end"};
  d.parents = {-1, 0, 1, 2, 3, 4};
  d.rest_offsets = {{0, 5, 0}, {0.5, -0.2, 0}, {0, -2, 0.2}, {0, -1.8, -0.3}, {0, -0.6, 0.3}, {0, -0.1, 0.3}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  std::vector<Vec3> lt(d.rest_offsets);
  std::vector<Quat> lr = {axis_angle({0, 1, 0}, 0.4), axis_angle({1, 0, 0}, -0.3), axis_angle({1, 0, 0}, 0.5),
                          axis_angle({0, 0, 1}, 0.1), axis_angle({1, 0, 0}, -0.7), Quat{}};
  std::vector<Vec3> wp(6);
  std::vector<Quat> wr(6);
  ForwardKinematicsJob fk{&*sk, lt, lr, wp, wr};
  REQUIRE(fk.run());
  // The toe (4) is not in the chain: the ankle's link runs to the toe's end over it.
  const std::vector<int> chain = {1, 2, 3, 5};
  std::vector<Vec3> old_p, new_p(chain.size());
  for (int j : chain) old_p.push_back(wp[j]);
  const Vec3 target = old_p.back() + Vec3{0.3, 0.6, -0.2};
  LegIkJob ik;
  ik.positions = old_p;
  ik.target = target;
  ik.solved_positions = new_p;
  REQUIRE(ik.run().distance < 1e-5);
  const Quat toe_before = lr[4];
  LegRotationJob back{&*sk, chain, old_p, new_p, wr, lr};
  REQUIRE(back.validate());
  back.run();
  CHECK(lr[4].w == toe_before.w);
  CHECK(lr[4].x == toe_before.x);
  REQUIRE(fk.run());
  for (size_t i = 0; i < chain.size(); ++i) CHECK(dist(wp[chain[i]], new_p[i]) < 1e-9);
  CHECK(dist(wp[5], target) < 1e-5);
  // A chain out of order, or through a joint that is no ancestor, is refused.
  const std::vector<int> reversed = {3, 2, 1}, sideways = {0, 5, 4};
  std::vector<Vec3> three(3);
  CHECK_FALSE(LegRotationJob{&*sk, reversed, three, three, wr, lr}.validate());
  CHECK_FALSE(LegRotationJob{&*sk, sideways, three, three, wr, lr}.validate());
}

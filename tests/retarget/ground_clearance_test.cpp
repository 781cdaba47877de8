// Ground clearance: which joints may turn, and a drooping tail lifted to the ground and no further, checked by
// a forward kinematics of the test's own (rotation matrices, not engine FK).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/math.h"
#include "retarget/ground_clearance.h"
#include "tests/retarget/matrix_fk.h"

using namespace p2m;
using namespace p2m::retarget;
using engine::Vec3;
using p2m::test::matrix_fk;

namespace {

// A pelvis 0.5 above the ground with a leg standing on it (hip, knee, foot, toe), a three-bone tail behind
// and a low neck (0.15 above the ground) with a head in front.
enum : int { kPelvis, kHip, kKnee, kFoot, kToe, kTail1, kTail2, kTail3, kNeck, kHead };
engine::Skeleton test_skeleton() {
  engine::SkeletonDesc d;
  d.names = {"pelvis", "hip", "knee", "foot", "toe", "tail1", "tail2", "tail3", "neck", "head"};
  d.parents = {-1, 0, 1, 2, 3, 0, 5, 6, 0, 8};
  d.rest_offsets = {{0, 0.5, 0}, {0.1, 0, 0},     {0, -0.25, 0}, {0, -0.25, 0}, {0, 0, 0.05},
                    {0, 0, -0.2}, {0, 0, -0.3}, {0, 0, -0.3},  {0, -0.35, 0.3}, {0, 0.1, 0.2}};
  auto sk = engine::Skeleton::build(d);
  REQUIRE(sk);
  return *sk;
}

constexpr int kFrames = 60;

// The tail droops from level to 70 degrees down and back (its tip reaches 0.5 - 0.8 sin 70 = -0.25, under the
// ground from about 39 degrees on); the head nods down to 100 degrees, 0.06 under the ground.
engine::Motion drooping_motion(const engine::Skeleton& sk) {
  engine::MotionDesc m;
  m.frame_count = kFrames;
  m.joint_count = sk.joint_count();
  for (int t = 0; t < kFrames; ++t) {
    const double s = std::sin(engine::kPi * t / (kFrames - 1));
    for (int j = 0; j < sk.joint_count(); ++j) {
      engine::Quat q{};
      if (j == kTail1) q = engine::axis_angle({1, 0, 0}, -engine::deg_to_rad(70) * s);
      if (j == kNeck) q = engine::axis_angle({1, 0, 0}, engine::deg_to_rad(100) * s);
      if (j == kTail2) q = engine::axis_angle({0, 1, 0}, 0.2 * s);  // a sideways curl the lift must keep
      m.local_translations.push_back(sk.rest_offset(j));
      m.local_rotations.push_back(q);
    }
  }
  auto built = engine::Motion::build(std::move(m), sk);
  REQUIRE(built);
  return *built;
}

// The clearance of `motion` with the test skeleton's foot held, the ground at 0.
GroundClearanceInput clearance_input(const engine::Skeleton& sk, const engine::Motion& motion) {
  GroundClearanceInput input;
  input.skeleton = &sk;
  input.motion = &motion;
  input.feet = {kFoot};
  input.ground_height = 0;
  return input;
}

}  // namespace

TEST_CASE("ground clearance: only joints that carry no foot and hang below none may turn") {
  const engine::Skeleton sk = test_skeleton();
  const std::vector<unsigned char> t = turnable_joints(sk, {kFoot});
  const std::vector<unsigned char> want = {0, 0, 0, 0, 0, 1, 1, 1, 1, 1};  // toe: below the foot
  CHECK(t == want);
  CHECK(turnable_joints(sk, {})[kPelvis] == 0);  // the root never turns
}

TEST_CASE("ground clearance: a drooping tail and a nodding head are lifted to the ground, no further") {
  const engine::Skeleton sk = test_skeleton();
  const engine::Motion in = drooping_motion(sk);
  auto out = clear_ground(clearance_input(sk, in));
  REQUIRE(out);
  int lifted = 0;
  double largest_step_in = 0, largest_step_out = 0;
  for (int t = 0; t < kFrames; ++t) {
    const std::vector<Vec3> a = matrix_fk(sk, in, t), b = matrix_fk(sk, *out, t);
    double low_in = 1e9, low_out = 1e9;
    for (int j = 0; j < sk.joint_count(); ++j) {
      low_in = std::min(low_in, a[j].y);
      low_out = std::min(low_out, b[j].y);
    }
    CHECK(low_out >= -1e-9);
    for (int j : {kPelvis, kHip, kKnee, kFoot, kToe, kTail1, kNeck})  // the body and the leg stay; so do the bases
      CHECK(engine::length(a[j] - b[j]) < 1e-12);
    for (int j = 1; j < sk.joint_count(); ++j)  // bones keep their lengths
      CHECK(std::fabs(engine::length(b[j] - b[sk.parent(j)]) - engine::length(a[j] - a[sk.parent(j)])) < 1e-9);
    if (low_in >= 0) {
      for (int j = 0; j < sk.joint_count(); ++j) CHECK(engine::length(a[j] - b[j]) == 0.0);
    } else {
      ++lifted;
      CHECK(low_out < 1e-9);  // touching: lifted just to the ground
      CHECK(b[kTail3].x * a[kTail3].x > 0);  // the curl stays on its side
    }
    if (t > 0) {
      const std::vector<Vec3> pa = matrix_fk(sk, in, t - 1), pb = matrix_fk(sk, *out, t - 1);
      for (int j : {kTail3, kHead}) {
        largest_step_in = std::max(largest_step_in, engine::length(a[j] - pa[j]));
        largest_step_out = std::max(largest_step_out, engine::length(b[j] - pb[j]));
      }
    }
  }
  CHECK(lifted > 10);
  CHECK(lifted < kFrames);
  CHECK(largest_step_out <= 1.5 * largest_step_in);  // no pop where the lift starts or ends
}

TEST_CASE("ground clearance: bad input is refused with a message") {
  const engine::Skeleton sk = test_skeleton();
  const engine::Motion in = drooping_motion(sk);
  GroundClearanceInput input = clearance_input(sk, in);
  input.feet = {42};
  auto out = clear_ground(input);
  REQUIRE_FALSE(out);
  CHECK(out.message().find("ground clearance") != std::string::npos);
  CHECK(out.message().find("foot joint index out of range") != std::string::npos);
  input.feet = {kFoot};
  input.ground_height = std::nan("");
  CHECK_FALSE(clear_ground(input));
}

// Foot lock: each step against hand-computed values, and the whole cleanup on a synthetic leg motion that
// slides and sinks, checked by a forward kinematics of the test's own (rotation matrices, not engine FK).
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "engine/math.h"
#include "retarget/foot_lock.h"
#include "tests/retarget/matrix_fk.h"

using namespace p2m;
using namespace p2m::retarget;
using engine::Vec3;
using p2m::test::matrix_fk;

namespace {

// A pelvis with a spine and head, a three-bone left leg (FABRIK) and a two-bone right leg (analytic).
engine::Skeleton test_skeleton() {
  engine::SkeletonDesc d;
  d.names = {"pelvis", "spine", "head", "hipL", "kneeL", "ankleL", "pawL", "hipR", "kneeR", "footR"};
  d.parents = {-1, 0, 1, 0, 3, 4, 5, 0, 7, 8};
  d.rest_offsets = {{0, 1, 0},         {0, 0.1, 0.3},     {0, 0.2, 0.2}, {0.2, 0, 0},  {0, -0.45, 0.05},
                    {0, -0.4, -0.08},  {0, -0.15, 0.05},  {-0.2, 0, 0},  {0, -0.5, 0.05}, {0, -0.48, 0}};
  auto sk = engine::Skeleton::build(d);
  REQUIRE(sk);
  return *sk;
}

constexpr int kFrames = 90;
constexpr double kH = 1.2;

// The body walks forward and sinks 0.15 over the clip while the legs swing about X in opposite phase:
// every stance slides and ends under the ground.
engine::Motion sliding_sinking_motion(const engine::Skeleton& sk) {
  engine::MotionDesc m;
  m.frame_count = kFrames;
  m.joint_count = sk.joint_count();
  for (int t = 0; t < kFrames; ++t) {
    const double phase = 2 * engine::kPi * t / 30.0;
    for (int j = 0; j < sk.joint_count(); ++j) {
      Vec3 tr = sk.rest_offset(j);
      engine::Quat q{};
      if (j == 0) tr = {0, 1.0 - 0.15 * t / (kFrames - 1), 0.012 * t};
      if (j == 3) q = engine::axis_angle({1, 0, 0}, 0.35 * std::sin(phase));
      if (j == 7) q = engine::axis_angle({1, 0, 0}, -0.35 * std::sin(phase));
      if (j == 4 || j == 8) q = engine::axis_angle({1, 0, 0}, -0.15);
      m.local_translations.push_back(tr);
      m.local_rotations.push_back(q);
    }
  }
  auto mo = engine::Motion::build(m, sk);
  REQUIRE(mo);
  return *mo;
}

// Stance while the leg swings backward (the half period where sin falls), a frame of flicker inside.
std::vector<unsigned char> stance_labels(double sign) {
  std::vector<unsigned char> c(kFrames, 0);
  for (int t = 1; t < kFrames; ++t) c[t] = sign * std::cos(2 * engine::kPi * t / 30.0) < -0.2 ? 1 : 0;
  for (int t = 1; t + 1 < kFrames; ++t)
    if (c[t - 1] && c[t] && c[t + 1] && t % 15 == 0) c[t] = 0;
  return c;
}

FootLockInput test_input(const engine::Skeleton& sk, const engine::Motion& m) {
  FootLockInput in;
  in.skeleton = &sk;
  in.motion = &m;
  in.feet = {{6, -1, stance_labels(1)}, {9, 7, stance_labels(-1)}};
  in.up = engine::UpAxis::Y;
  in.ground_height = 0;
  in.height = kH;
  return in;
}

}  // namespace

TEST_CASE("contact_intervals bridges short breaks, drops short contacts and pins from the frame before") {
  const std::vector<unsigned char> c = {0, 1, 1, 0, 1, 1, 1, 0, 0, 0, 1, 0, 0, 1, 1, 1, 1};
  FootLockOptions o;
  o.gap_frames = 1;
  o.min_contact_frames = 3;
  const std::vector<ContactInterval> r = contact_intervals(c, o);
  REQUIRE(r.size() == 2);
  CHECK(r[0].first == 0);  // labels 1..6 (the break at 3 bridged) pin frames 0..6
  CHECK(r[0].last == 6);
  CHECK(r[1].first == 12);  // the lone label at 10 is too short; 13..16 pins 12..16
  CHECK(r[1].last == 16);
}

TEST_CASE("lock_offsets pin contacts, fade alone over long swings and ease pin to pin over short ones") {
  // A foot moving +1 in x per frame; contacts [5, 8] and [11, 13] (a swing of two frames) and [30, 31].
  std::vector<Vec3> track;
  for (int t = 0; t < 40; ++t) track.push_back({static_cast<double>(t), 0, 0});
  const std::vector<ContactInterval> iv = {{5, 8}, {11, 13}, {30, 31}};
  const std::vector<Vec3> pins = {{6, 0, 0}, {12, 0, 0}, {30, 0, 0}};
  const std::vector<Vec3> off = lock_offsets(track, iv, pins, 2);
  auto x = [&](int t) { return off[t].x; };
  // Inside a contact the foot is on its pin.
  for (int t = 5; t <= 8; ++t) CHECK(x(t) == doctest::Approx(6.0 - t));
  for (int t = 11; t <= 13; ++t) CHECK(x(t) == doctest::Approx(12.0 - t));
  // Before the first contact: fade in over 2 frames, smoothstep(1/3) = 7/27 and smoothstep(2/3) = 20/27 of
  // the first frame's correction (+1).
  CHECK(x(2) == 0.0);
  CHECK(x(3) == doctest::Approx(7.0 / 27));
  CHECK(x(4) == doctest::Approx(20.0 / 27));
  // The short swing 9..10 eases from -2 (end of the first) to +1 (start of the second): s = smoothstep(1/3), smoothstep(2/3).
  CHECK(x(9) == doctest::Approx(-2 + 3 * 7.0 / 27));
  CHECK(x(10) == doctest::Approx(-2 + 3 * 20.0 / 27));
  // The long swing 14..29: -1 fades out over 14, 15; nothing in the middle; 0 fades in to frame 30 (its pin is its track).
  CHECK(x(14) == doctest::Approx(-20.0 / 27));
  CHECK(x(15) == doctest::Approx(-7.0 / 27));
  for (int t = 16; t < 30; ++t) CHECK(x(t) == 0.0);
  CHECK(x(31) == doctest::Approx(-1.0));
  CHECK(x(32) == doctest::Approx(-20.0 / 27));
  CHECK(x(34) == 0.0);
}

TEST_CASE("root_offset lowers the root just enough for a 3-4-5 reach, and not at all when it reaches") {
  // Hip 10 above a target 3 to the side, span at most 5: the hip must come down to 4 above it.
  CHECK(root_offset({{{0, 10, 0}, {3, 0, 0}, 2, 5}}, 1) == doctest::Approx(-6));
  CHECK(root_offset({{{0, 3.5, 0}, {3, 0, 0}, 2, 5}}, 1) == doctest::Approx(0));
  // Folded past its minimum span (hip 1 above, at least 2): the root rises by 1.
  CHECK(root_offset({{{0, 1, 0}, {0, 0, 0}, 2, 5}}, 1) == doctest::Approx(1));
  // Two legs that cannot both be served: one allows [-10, -6], the other [1, 3]; the least squared
  // shortfall lies halfway between -6 and 1.
  CHECK(root_offset({{{0, 10, 0}, {0, 0, 0}, 0, 4}, {{5, 10, 0}, {5, 8, 0}, 3, 5}}, 1) == doctest::Approx(-2.5).epsilon(1e-6));
}

TEST_CASE("root_shift moves the root the least weighted distance that lets every leg reach") {
  using engine::Vec3;
  // One leg, equal costs: the nearest point of the reach ball, along the line from the hip to the target.
  const Vec3 to_target{3, -10, 0};
  const Vec3 d = root_shift({{{0, 10, 0}, {3, 0, 0}, 2, 5}}, 1, 1.0);
  const Vec3 expected = to_target * (1 - 5 / engine::length(to_target));
  for (int i = 0; i < 3; ++i) CHECK(d[i] == doctest::Approx(expected[i]).epsilon(1e-6));
  // Horizontal moves four times cheaper: the optimum sits on the ball where the weighted cost's gradient
  // (0.25 dx, dy) is parallel to the leg (dx - 3, 10 + dy) (the Lagrange condition).
  const Vec3 w = root_shift({{{0, 10, 0}, {3, 0, 0}, 2, 5}}, 1, 0.25);
  const Vec3 leg{w.x - 3, 10 + w.y, w.z};
  CHECK(engine::length(leg) == doctest::Approx(5).epsilon(1e-6));
  CHECK(0.25 * w.x * leg.y == doctest::Approx(w.y * leg.x).epsilon(1e-6));
  CHECK(w.x > expected.x);  // more of the move along the ground than with equal costs
  CHECK(w.z == doctest::Approx(0).scale(1));
  // A leg folded past its minimum span, the hip straight above: the root rises, whatever the cost.
  const Vec3 r = root_shift({{{0, 1, 0}, {0, 0, 0}, 2, 5}}, 1, 0.25);
  CHECK(r.y == doctest::Approx(1).epsilon(1e-6));
  CHECK(std::abs(r.x) + std::abs(r.z) < 1e-9);
  // With the ground made very dear it is root_offset: the same vertical offsets as above.
  CHECK(root_shift({{{0, 10, 0}, {3, 0, 0}, 2, 5}}, 1, 1e12).y == doctest::Approx(-6).epsilon(1e-5));
  CHECK(root_shift({{{0, 3.5, 0}, {3, 0, 0}, 2, 5}}, 1, 1e12).y == doctest::Approx(0).scale(1));
  // Two legs pulling apart: moving along the ground would shorten one and stretch the other, so the body
  // goes down, to 6 over the targets (the 8-6-10 triangle), or, out of reach even then, to their level,
  // where the shortfalls are least (root_offset's answer).
  const Vec3 apart = root_shift({{{0, 10, 0}, {-8, 0, 0}, 0, 10}, {{0, 10, 0}, {8, 0, 0}, 0, 10}}, 1, 0.25);
  CHECK(apart.y == doctest::Approx(-4).epsilon(1e-6));
  CHECK(std::abs(apart.x) + std::abs(apart.z) < 1e-6);
  const Vec3 out_of_reach = root_shift({{{0, 10, 0}, {-12, 0, 0}, 0, 10}, {{0, 10, 0}, {12, 0, 0}, 0, 10}}, 1, 0.25);
  CHECK(out_of_reach.y == doctest::Approx(-10).epsilon(1e-4));
  CHECK(root_offset({{{0, 10, 0}, {-12, 0, 0}, 0, 10}, {{0, 10, 0}, {12, 0, 0}, 0, 10}}, 1) == doctest::Approx(-10));
  CHECK(root_shift({}, 1, 0.25).y == 0.0);
}

TEST_CASE("root_shift stays small where four legs pull against each other (a Fox frame of D1_ex03)") {
  // Frame 418 of a Fox retarget of D1_ex03 (file units, H ~ 90): a plain Gauss-Newton step on the min_span
  // holes sent the root 22 H away; the line search keeps it near the legs.
  const std::vector<LegReach> legs = {
      {{-71.062, 46.214, -371.787}, {-76.261, 0.984, -360.187}, 19.1352, 46.8812},
      {{-62.041, 48.568, -361.429}, {-65.311, 3.402, -349.014}, 19.5592, 47.9201},
      {{-34.440, 48.422, -404.176}, {-19.915, 6.694, -409.213}, 16.9583, 39.2072},
      {{-25.410, 50.780, -393.827}, {-27.583, 6.694, -390.748}, 16.9583, 38.1562}};
  const engine::Vec3 d = root_shift(legs, 1, 0.25);
  CHECK(engine::length(d) < 0.1 * 90);
  for (const LegReach& l : legs) {
    const double span = engine::length(l.limb_root + d - l.target);
    CHECK(span <= l.max_span * (1 + 1e-4));
    CHECK(span >= l.min_span * (1 - 1e-4));
  }
}

TEST_CASE("smooth_root_offsets never asks less than a frame demands, and keeps a constant") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 0);
  std::vector<double> d(80, 0.0);
  for (int t = 20; t < 60; ++t) d[t] = (t % 7 == 0) ? u(rng) : 0.5 * u(rng);
  const std::vector<double> s = smooth_root_offsets(d, 3);
  for (size_t t = 0; t < d.size(); ++t) CHECK(s[t] <= d[t] + 1e-12);
  CHECK(s[0] == 0.0);
  const std::vector<double> c = smooth_root_offsets(std::vector<double>(30, 0.25), 3);
  for (double v : c) CHECK(v == doctest::Approx(0.25));
}

TEST_CASE("FootLockInput::validate names each bad input") {
  const engine::Skeleton sk = test_skeleton();
  const engine::Motion m = sliding_sinking_motion(sk);
  auto message = [&](auto&& edit) {
    FootLockInput in = test_input(sk, m);
    edit(in);
    const Status s = in.validate();
    return s ? std::string("ok") : s.message();
  };
  CHECK(message([](FootLockInput&) {}) == "ok");
  CHECK(message([](FootLockInput& in) { in.motion = nullptr; }).find("no skeleton or motion") != std::string::npos);
  CHECK(message([](FootLockInput& in) { in.height = 0; }).find("bad target height") != std::string::npos);
  CHECK(message([](FootLockInput& in) { in.ground_height = NAN; }).find("bad ground height") != std::string::npos);
  CHECK(message([](FootLockInput& in) { in.feet[0].joint = 42; }).find("foot 0: joint index out of range") != std::string::npos);
  CHECK(message([](FootLockInput& in) { in.feet[1].contact.pop_back(); }).find("foot 1: contact labels") != std::string::npos);
  CHECK(message([](FootLockInput& in) { in.feet[1].limb_root = 3; }).find("foot 1: no leg above 'footR'") != std::string::npos);
  CHECK(message([](FootLockInput& in) { in.feet[1] = {5, -1, in.feet[1].contact}; }).find("foot 1: its leg shares joint 'hipL' with foot 0") != std::string::npos);
}

TEST_CASE("foot lock pins a sliding, sinking gait on the ground, keeps bones and moves the root least") {
  const engine::Skeleton sk = test_skeleton();
  const engine::Motion raw = sliding_sinking_motion(sk);
  const FootLockInput in = test_input(sk, raw);
  FootLockOptions vertical_only;
  vertical_only.horizontal_root_cost = 0;
  double mean_drop[2] = {0, 0};
  for (const FootLockOptions& o : {FootLockOptions{}, vertical_only}) {
    const bool along_ground = o.horizontal_root_cost > 0;
    CAPTURE(along_ground);
    auto locked = foot_lock(in, o);
    REQUIRE(locked);
    const engine::Motion& out = *locked;
    REQUIRE(out.frame_count() == kFrames);
    for (size_t k = 0; k < in.feet.size(); ++k) {
      const int foot = in.feet[k].joint;
      const std::vector<ContactInterval> iv = contact_intervals(in.feet[k].contact, o);
      REQUIRE(iv.size() >= 2);
      double raw_slide = 0, raw_depth = 0;
      for (const ContactInterval& c : iv) {
        const Vec3 first = matrix_fk(sk, out, c.first)[foot];
        for (int t = c.first; t <= c.last; ++t) {
          const Vec3 p = matrix_fk(sk, out, t)[foot], r = matrix_fk(sk, raw, t)[foot];
          const Vec3 r0 = matrix_fk(sk, raw, c.first)[foot];
          CAPTURE(k);
          CAPTURE(t);
          CHECK(std::abs(p.y - in.ground_height) < 1e-4 * kH);
          CHECK(std::hypot(p.x - first.x, p.z - first.z) < 1e-4 * kH);
          raw_slide = std::max(raw_slide, std::hypot(r.x - r0.x, r.z - r0.z));
          raw_depth = std::min(raw_depth, r.y - in.ground_height);
        }
      }
      // The input does fail what the output passes: its stances slide and sink.
      CHECK(raw_slide > 0.05 * kH);
      CHECK(raw_depth < -0.05 * kH);
    }
    for (int t = 0; t < kFrames; ++t) {
      const std::vector<Vec3> p = matrix_fk(sk, out, t), r = matrix_fk(sk, raw, t);
      CAPTURE(t);
      for (int foot : {6, 9}) CHECK(p[foot].y > in.ground_height - 0.02 * kH);
      for (int j = 1; j < sk.joint_count(); ++j)
        CHECK(std::abs(engine::length(p[j] - p[sk.parent(j)]) - engine::length(sk.rest_offset(j))) < 1e-6);
      // Up and down only, or also along the ground by a fraction of the body's height; the spine and head
      // ride on the root unchanged.
      const double departure = std::hypot(p[0].x - r[0].x, p[0].z - r[0].z);
      CHECK(departure < (along_ground ? 0.1 * kH : 1e-12));
      for (int j : {1, 2}) CHECK(engine::length((p[j] - p[0]) - (r[j] - r[0])) < 1e-12);
      mean_drop[along_ground ? 0 : 1] += (r[0].y - p[0].y) / kFrames;
    }
  }
  // Following the pins along the ground, the body has to go down less far to reach them.
  CHECK(mean_drop[0] < mean_drop[1]);
}

TEST_CASE("foot lock pins a foot with a sole at the ground plus its sole") {
  const engine::Skeleton sk = test_skeleton();
  const engine::Motion raw = sliding_sinking_motion(sk);
  FootLockInput in = test_input(sk, raw);
  const double sole = 0.05 * kH;  // the right foot stands this high in its creature's own poses
  in.feet[1].sole = sole;
  auto locked = foot_lock(in);
  REQUIRE(locked);
  FootLockOptions o;
  for (size_t k = 0; k < in.feet.size(); ++k)
    for (const ContactInterval& c : contact_intervals(in.feet[k].contact, o))
      for (int t = c.first; t <= c.last; ++t) {
        CAPTURE(k);
        CAPTURE(t);
        CHECK(std::abs(matrix_fk(sk, *locked, t)[in.feet[k].joint].y - (in.ground_height + in.feet[k].sole)) < 1e-4 * kH);
      }
  // In swing it stays above its sole's height too.
  for (int t = 0; t < kFrames; ++t) CHECK(matrix_fk(sk, *locked, t)[9].y > in.ground_height + sole - 0.02 * kH);
  in.feet[1].sole = -0.01;
  CHECK(!in.validate());
  CHECK(in.validate().message().find("foot 1: bad sole height") != std::string::npos);
}

TEST_CASE("foot lock leaves a stance on nearly straight legs at its height") {
  // Standing with both feet planted, on legs at 0.90-0.98 of their length (a Fox walks so), the body
  // swaying 0.0005 a frame forward, so the feet slide a little off their pins: the legs reach almost as far
  // as they are, and the root must hardly drop. With the soft reach as every leg's limit it was lowered
  // until each leg spanned 0.9 of its length (~0.06 here).
  const engine::Skeleton sk = test_skeleton();
  engine::MotionDesc d;
  d.frame_count = kFrames;
  d.joint_count = sk.joint_count();
  const auto bent = [](int j) {
    if (j == 4 || j == 8) return engine::axis_angle({1, 0, 0}, -0.6);  // knees
    if (j == 3 || j == 7) return engine::axis_angle({1, 0, 0}, 0.3);  // hips
    return engine::Quat{};
  };
  for (int t = 0; t < kFrames; ++t)
    for (int j = 0; j < sk.joint_count(); ++j) {
      d.local_translations.push_back(j == 0 ? sk.rest_offset(0) + Vec3{0, 0, 0.0005 * (t - kFrames / 2)} : sk.rest_offset(j));
      d.local_rotations.push_back(bent(j));
    }
  auto standing = engine::Motion::build(d, sk);
  REQUIRE(standing);
  const std::vector<Vec3> p0 = matrix_fk(sk, *standing, kFrames / 2);
  const double ground = std::min(p0[6].y, p0[9].y);
  for (auto [foot, hip] : {std::pair{6, 3}, std::pair{9, 7}}) {
    double length = 0;
    for (int j = foot; j != hip; j = sk.parent(j)) length += engine::length(sk.rest_offset(j));
    const double span = engine::length(p0[foot] - p0[hip]);
    CAPTURE(foot);
    REQUIRE(span > 0.9 * length);
    REQUIRE(span < 0.98 * length);
  }
  FootLockInput in = test_input(sk, *standing);
  in.ground_height = ground;
  in.feet[0].sole = p0[6].y - ground;
  in.feet[1].sole = p0[9].y - ground;
  for (FootLockFoot& f : in.feet) f.contact.assign(kFrames, 1);
  auto out = foot_lock(in);
  REQUIRE(out);
  const std::vector<Vec3> first = matrix_fk(sk, *out, 0);
  for (int t = 0; t < kFrames; ++t) {
    const std::vector<Vec3> p = matrix_fk(sk, *out, t);
    CAPTURE(t);
    CHECK(std::abs(p[0].y - p0[0].y) < 0.005);
    for (int foot : {6, 9}) {
      CHECK(engine::length(p[foot] - first[foot]) < 1e-4 * kH);  // held on its pin
      CHECK(engine::length(p[foot] - p0[foot]) < 1e-3);          // the middle of its slide
    }
  }
}

TEST_CASE("body_floor_joints: what carries the legs and the first joint hung on it; body_floor_offsets by hand") {
  const engine::Skeleton sk = test_skeleton();
  // Legs hipL..pawL and hipR..footR hang from the pelvis: it carries them, the spine hangs on it, the head
  // (on the spine) is the ground clearance's to lift.
  CHECK(body_floor_joints(sk, 0, {{3, 4, 5, 6}, {7, 8, 9}}) == std::vector<int>{0, 1});
  // A body joint below the pelvis (none here but the legs): only its subtree moves with the offset.
  CHECK(body_floor_joints(sk, 1, {{3, 4, 5, 6}, {7, 8, 9}}) == std::vector<int>{1});
  // Two frames of three joints; joints 0 and 2 count: frame 0 lowest at -0.2 -> 0.2; frame 1 lowest at 0.1 ->
  // -0.1 (the root may go 0.1 down); no joints -> no bound.
  const std::vector<Vec3> world = {{0, -0.1, 0}, {0, -5, 0}, {0, -0.2, 0}, {0, 0.3, 0}, {0, -5, 0}, {0, 0.1, 0}};
  const std::vector<double> lift = body_floor_offsets(world, 3, {0, 2}, 1, 0.0);
  REQUIRE(lift.size() == 2);
  CHECK(lift[0] == doctest::Approx(0.2));
  CHECK(lift[1] == doctest::Approx(-0.1));
  CHECK(std::isinf(body_floor_offsets(world, 3, {}, 1, 0.0)[0]));
}

TEST_CASE("foot lock raises a body lying into the ground to it, and only with keep_body_above_ground") {
  const engine::Skeleton sk = test_skeleton();
  // The pelvis sinks from 0.3 to 0.06 under the ground, legs folded forward; nothing in contact and the
  // swing feet left where they are, so no leg asks anything of the root: only the body's floor does.
  engine::MotionDesc d;
  d.frame_count = kFrames;
  d.joint_count = sk.joint_count();
  for (int t = 0; t < kFrames; ++t)
    for (int j = 0; j < sk.joint_count(); ++j) {
      Vec3 tr = sk.rest_offset(j);
      if (j == 0) tr = {0, 0.3 - 0.36 * t / (kFrames - 1), 0};
      d.local_translations.push_back(tr);
      d.local_rotations.push_back(j == 3 || j == 7 ? engine::axis_angle({1, 0, 0}, -1.5) : engine::Quat{});
    }
  auto lying = engine::Motion::build(std::move(d), sk);
  REQUIRE(lying);
  FootLockInput in = test_input(sk, *lying);
  for (FootLockFoot& f : in.feet) f.contact.assign(kFrames, 0);
  FootLockOptions o;
  o.keep_swing_above_ground = false;
  auto out = foot_lock(in, o);
  o.keep_body_above_ground = false;
  auto off = foot_lock(in, o);
  REQUIRE(out);
  REQUIRE(off);
  double lowest_on = 1e9, lowest_off = 1e9, most_raised = 0;
  for (int t = 0; t < kFrames; ++t) {
    const std::vector<Vec3> p = matrix_fk(sk, *out, t), q = matrix_fk(sk, *off, t), r = matrix_fk(sk, *lying, t);
    for (int j : {0, 1}) {
      lowest_on = std::min(lowest_on, p[j].y);
      lowest_off = std::min(lowest_off, q[j].y);
    }
    most_raised = std::max(most_raised, p[0].y - r[0].y);
    CHECK(engine::length(q[0] - r[0]) < 1e-12);  // off: the root untouched
  }
  CHECK(lowest_on > -1e-9);
  CHECK(lowest_off < -0.05);
  CHECK(most_raised == doctest::Approx(0.06).epsilon(1e-6));  // as far as the deepest frame needs, no further
}

TEST_CASE("ik_chain passes the joint above the foot by on legs of three bones or more, and only then") {
  CHECK(ik_chain({3, 4, 5, 6}, true) == std::vector<int>{3, 4, 6});
  CHECK(ik_chain({3, 4, 5, 6}, false) == std::vector<int>{3, 4, 5, 6});
  CHECK(ik_chain({7, 8, 9}, true) == std::vector<int>{7, 8, 9});
}

TEST_CASE("foot lock keeps the ankle's bend of a three-bone leg, still pinning the foot; without it the ankle turns") {
  const engine::Skeleton sk = test_skeleton();
  const engine::Motion raw = sliding_sinking_motion(sk);
  const FootLockInput in = test_input(sk, raw);
  const int ankle = 5, paw = 6;
  FootLockOptions keep, free;
  free.keep_foot_bend = false;
  auto kept = foot_lock(in, keep), bent = foot_lock(in, free);
  REQUIRE(kept);
  REQUIRE(bent);
  double kept_turn = 0, free_turn = 0;
  for (int t = 0; t < kFrames; ++t) {
    const auto angle = [&](const engine::Motion& m) {
      const engine::Quat d = engine::conjugate(raw.rotation(t, ankle)) * m.rotation(t, ankle);
      return 2 * std::acos(std::min(1.0, std::abs(d.w)));
    };
    kept_turn = std::max(kept_turn, angle(*kept));
    free_turn = std::max(free_turn, angle(*bent));
  }
  CHECK(kept_turn < 1e-9);
  CHECK(free_turn > 0.05);  // FABRIK over the whole leg does bend the ankle: the option changes something
  FootLockOptions o;
  for (const ContactInterval& c : contact_intervals(in.feet[0].contact, o)) {
    const Vec3 first = matrix_fk(sk, *kept, c.first)[paw];
    for (int t = c.first; t <= c.last; ++t) {
      const Vec3 p = matrix_fk(sk, *kept, t)[paw];
      CAPTURE(t);
      CHECK(std::abs(p.y - in.ground_height) < 1e-4 * kH);
      CHECK(std::hypot(p.x - first.x, p.z - first.z) < 1e-4 * kH);
    }
  }
}

TEST_CASE("foot lock falls back to the whole leg when the foot folds back onto the knee") {
  // A shin and a foot of the same length: with the ankle bent by 180 degrees the toe sits on the knee,
  // and the link from the knee over the ankle has no length to aim.
  engine::SkeletonDesc d;
  d.names = {"pelvis", "hip", "knee", "ankle", "toe"};
  d.parents = {-1, 0, 1, 2, 3};
  d.rest_offsets = {{0, 1, 0}, {0.2, 0, 0}, {0, -0.45, 0.05}, {0, -0.4, 0}, {0, -0.4, 0}};
  auto sk = engine::Skeleton::build(d);
  REQUIRE(sk);
  engine::MotionDesc m;
  m.frame_count = 40;
  m.joint_count = 5;
  for (int t = 0; t < m.frame_count; ++t)
    for (int j = 0; j < 5; ++j) {
      Vec3 tr = sk->rest_offset(j);
      if (j == 0) tr = {0, 0.9 - 0.002 * t, 0.01 * t};  // sinking and sliding
      m.local_translations.push_back(tr);
      m.local_rotations.push_back(j == 3 && t >= 10 && t < 20 ? engine::axis_angle({1, 0, 0}, engine::kPi) : engine::Quat{});
    }
  auto raw = engine::Motion::build(m, *sk);
  REQUIRE(raw);
  FootLockInput in;
  in.skeleton = &*sk;
  in.motion = &*raw;
  in.feet = {{4, 1, std::vector<unsigned char>(40, 1)}};
  in.feet[0].contact[0] = 0;
  in.ground_height = 0;
  in.height = 1.0;
  auto locked = foot_lock(in);
  REQUIRE_MESSAGE(locked, locked.message());
  // The toe reaches its pin on the folded frames too: the whole leg bends where the short link could not.
  const Vec3 pin = matrix_fk(*sk, *locked, 1)[4];
  for (int t = 1; t < 40; ++t) {
    const Vec3 p = matrix_fk(*sk, *locked, t)[4];
    CAPTURE(t);
    CHECK(std::abs(p.y - in.ground_height) < 1e-4);
    CHECK(std::hypot(p.x - pin.x, p.z - pin.z) < 1e-4);
  }
}

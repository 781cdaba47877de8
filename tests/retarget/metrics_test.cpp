// Metrics against values computed by hand on tiny synthetic motions.
#include <doctest/doctest.h>

#include <cmath>

#include "retarget/metrics.h"

using namespace p2m;
using namespace p2m::retarget;
using engine::Vec3;

namespace {

PositionTrack one_joint(const std::vector<Vec3>& p) { return {static_cast<int>(p.size()), 1, p}; }

PoseSet poses_1d(const std::vector<double>& xs) {
  PoseSet s;
  s.count = static_cast<int>(xs.size());
  s.joints = 1;
  for (double x : xs) s.p.push_back({x, 0, 0});
  return s;
}

// root + one child at (1,0,0); per frame the root translation and root / child rotations.
struct Chain2 {
  engine::Skeleton sk;
  Chain2() {
    engine::SkeletonDesc d;
    d.names = {"root", "tip"};
    d.parents = {-1, 0};
    d.rest_offsets = {{0, 0, 0}, {1, 0, 0}};
    sk = *engine::Skeleton::build(d);
  }
  engine::Motion motion(const std::vector<Vec3>& root, const std::vector<engine::Quat>& root_rot,
                        const std::vector<engine::Quat>& tip_rot) const {
    engine::MotionDesc d;
    d.frame_count = static_cast<int>(root.size());
    d.joint_count = 2;
    for (size_t t = 0; t < root.size(); ++t) {
      d.local_translations.insert(d.local_translations.end(), {root[t], {1, 0, 0}});
      d.local_rotations.insert(d.local_rotations.end(), {root_rot[t], tip_rot[t]});
    }
    return *engine::Motion::build(d, sk);
  }
};

}  // namespace

TEST_CASE("constant-acceleration motion has zero jitter") {
  std::vector<Vec3> p;
  for (int t = 0; t < 10; ++t) p.push_back({0.5 * 3.0 * t * t + 2.0 * t, -1.0 * t * t, 7.0});
  CHECK(mean_jitter(one_joint(p), 1.0) < 1e-9);
}

TEST_CASE("a zig-zag of amplitude a has jitter 8a / H x 100") {
  // p alternates +a, -a: every third difference is +-8a.
  const double a = 0.25, h = 2.0;
  std::vector<Vec3> p;
  for (int t = 0; t < 9; ++t) p.push_back({t % 2 == 0 ? a : -a, 0, 0});
  CHECK(mean_jitter(one_joint(p), h) == doctest::Approx(100.0 * 8 * a / h));
}

TEST_CASE("the jitter split charges a shaking root to the root and a shaking limb to the poses") {
  // Two joints: the root zig-zags with amplitude a along x, the second joint rides on it at +1 in y and
  // zig-zags by b along z of its own. Third differences: root +-8a, child (+-8a, 0, +-8b).
  const double a = 0.25, b = 0.5, h = 2.0;
  PositionTrack tr{9, 2, {}};
  for (int t = 0; t < 9; ++t) {
    const double s = t % 2 == 0 ? 1.0 : -1.0;
    tr.p.push_back({s * a, 0, 0});
    tr.p.push_back({s * a, 1, s * b});
  }
  const JitterSplit split = jitter_split(tr, h);
  CHECK(split.root == doctest::Approx(100.0 * 8 * a / h));
  // Relative to the root: the root itself contributes 0, the child 8b; averaged over the 2 joints.
  CHECK(split.root_relative == doctest::Approx(100.0 * 8 * b / h / 2));
  // The whole: root 8a and child 8 sqrt(a^2 + b^2), averaged.
  CHECK(mean_jitter(tr, h) == doctest::Approx(100.0 * (8 * a + 8 * std::sqrt(a * a + b * b)) / h / 2));
}

TEST_CASE("jitter of fewer than four frames is 0") { CHECK(mean_jitter(one_joint({{}, {1, 0, 0}, {5, 0, 0}}), 1) == 0); }

TEST_CASE("contact consistency is the share of agreeing labels") {
  CHECK(contact_consistency({0, 1, 1, 0}, {0, 1, 0, 0}) == doctest::Approx(0.75));
  CHECK(contact_consistency({0, 1, 1, 1, 0, 0}, {0, 1, 1, 1, 0, 0}) == doctest::Approx(1.0));
}

TEST_CASE("foot sliding averages the ground-plane displacement of labelled frames only") {
  // One foot: moves 0.01 along x per frame and 0.5 up (ignored); labelled in contact on frames
  // 1 and 2, free on frame 3 where it jumps by 1.
  const PositionTrack tr = one_joint({{0, 0, 0}, {0.01, 0.5, 0}, {0.02, 1.0, 0}, {1.02, 0, 0}});
  const double s = foot_sliding(tr, {0}, {0, 1, 1, 0}, 2.0, 1);
  CHECK(s == doctest::Approx(100.0 * 0.01 / 2.0));
  CHECK(foot_sliding(tr, {0}, {0, 0, 0, 0}, 2.0, 1) == 0.0);
}

TEST_CASE("the ground is the median over frames of the lowest foot") {
  // Two feet (joints 0 and 1) over 5 frames; lowest per frame: 0.1, 0.0, 0.2, -3 (a foot tucked under
  // a lying body), 0.1 -> sorted -3, 0, 0.1, 0.1, 0.2: median 0.1 (Y up).
  const PositionTrack tr{5, 2, {{0, 0.1, 0}, {0, 0.5, 0}, {0, 0.0, 0}, {0, 0.3, 0}, {0, 0.4, 0}, {0, 0.2, 0},
                                {0, -3, 0}, {0, 1, 0}, {0, 0.1, 0}, {0, 0.1, 0}}};
  CHECK(ground_height(tr, {0, 1}, 1) == doctest::Approx(0.1));
  // Four frames: lowest 0.1, 0.0, 0.2, -3 -> the mean of the middle two (0.0 and 0.1).
  const PositionTrack even{4, 2, {tr.p.begin(), tr.p.begin() + 8}};
  CHECK(ground_height(even, {0, 1}, 1) == doctest::Approx(0.05));
  CHECK(ground_height(tr, {}, 1) == 0.0);
}

TEST_CASE("foot_soles: each foot's lower-quartile height above the frame's lowest foot, by hand") {
  // Y up, 8 frames, three feet. Foot 0 is the lowest in every frame: 0. Foot 1 stands 0.3 above foot 0 and
  // swings to 1.0 on frames 5-7 (3 of 8): sorted 0.3 x5, 1.0 x3, the quartile (index 2) 0.3. Foot 2 is the
  // lowest with foot 0 on frames 0-3 and lifted to 0.5 on frames 4-7: sorted 0 x4, 0.5 x4 -> 0.
  std::vector<Vec3> p;
  for (int t = 0; t < 8; ++t) {
    const double body = 0.1 * t;  // the whole creature rises: heights count from each frame's lowest foot
    p.push_back({0, body, 0});
    p.push_back({0, body + (t >= 5 ? 1.0 : 0.3), 0});
    p.push_back({0, body + (t >= 4 ? 0.5 : 0.0), 0});
  }
  const PositionTrack tr{8, 3, p};
  const std::vector<double> soles = foot_soles(tr, {0, 1, 2}, 1);
  REQUIRE(soles.size() == 3);
  CHECK(soles[0] == doctest::Approx(0.0));
  CHECK(soles[1] == doctest::Approx(0.3));
  CHECK(soles[2] == doctest::Approx(0.0));
  CHECK(foot_soles(PositionTrack{0, 3, {}}, {0, 1, 2}, 1) == std::vector<double>(3, 0.0));
}

TEST_CASE("grounding metrics measure each foot from its own ground") {
  // H = 1, Y up, one frame, both feet labelled. Foot 0 at 0.0 on ground 0; foot 1 at 0.05 with ground
  // 0.3 (its sole): 0.25 under it, so the frame counts as penetrating and its planted height is 0.25.
  const PositionTrack tr{1, 2, {{0, 0.0, 0}, {0, 0.05, 0}}};
  const GroundMetrics g = ground_metrics(tr, {0, 1}, {1, 1}, {0.0, 0.3}, 1.0, 1);
  CHECK(g.contact_height == doctest::Approx(0.125));
  CHECK(g.penetration == doctest::Approx(1.0));
  // At its sole it reads 0 like the other.
  const PositionTrack on{1, 2, {{0, 0.0, 0}, {0, 0.3, 0}}};
  const GroundMetrics h = ground_metrics(on, {0, 1}, {1, 1}, {0.0, 0.3}, 1.0, 1);
  CHECK(h.contact_height == doctest::Approx(0.0));
  CHECK(h.penetration == 0.0);
}

TEST_CASE("grounding metrics: planted height, penetration and source contact share by hand") {
  // H = 2, ground 0.1, Z up. Two feet over 4 frames; heights (z) foot 0: 0.1, 0.3, 0.0, 0.1;
  // foot 1: 0.14, 0.1, 0.1, -0.5. Source labels: foot 0 on frames 1, 2; foot 1 on frame 3.
  // |h - ground| / H on labelled entries: 0.1, 0.05, 0.3 -> mean 0.15. Below ground by more than
  // 0.02 H = 0.04: frame 2 (foot 0 at -0.1 -> -0.05 H) and frame 3 (foot 1 at -0.3 H): 2 of 4 frames.
  // Frame 0: foot 1 at +0.02 H, not below. Labelled: 3 of 8 entries.
  const PositionTrack tr{4, 2, {{0, 0, 0.1}, {0, 0, 0.14}, {0, 0, 0.3}, {0, 0, 0.1}, {0, 0, 0.0}, {0, 0, 0.1},
                                {0, 0, 0.1}, {0, 0, -0.5}}};
  const std::vector<unsigned char> labels = {0, 0, 1, 0, 1, 0, 0, 1};
  const GroundMetrics g = ground_metrics(tr, {0, 1}, labels, {0.1, 0.1}, 2.0, 2);
  CHECK(g.contact_height == doctest::Approx(0.15));
  CHECK(g.penetration == doctest::Approx(0.5));
  CHECK(g.source_contact == doctest::Approx(3.0 / 8.0));
  CHECK(g.contact_entries == 3);
  // A stricter tolerance (0.01 H = 0.02): frame 0's foot 1 is above, still 2 frames.
  CHECK(ground_metrics(tr, {0, 1}, labels, {0.1, 0.1}, 2.0, 2, 0.01).penetration == doctest::Approx(0.5));
  // No labels: no planted height, nothing in contact.
  const GroundMetrics none = ground_metrics(tr, {0, 1}, std::vector<unsigned char>(8, 0), {0.1, 0.1}, 2.0, 2);
  CHECK(none.contact_height == 0.0);
  CHECK(none.source_contact == 0.0);
}

TEST_CASE("share_below: frames with any of the given joints more than the tolerance under the floor") {
  // Three joints over 4 frames, H = 1, floor 0, Y up, tolerance 0.02: joint 2 (a tail) under at -0.05 on
  // frames 1 and 2, joint 0 (a foot) under at -0.03 on frame 3, joint 1 at exactly -0.02 (not more) on 0.
  const PositionTrack tr{4, 3, {{0, 0, 0}, {0, -0.02, 0}, {0, 0.1, 0},    // frame 0: nothing more than 0.02 under
                                {0, 0, 0}, {0, 0.2, 0}, {0, -0.05, 0},     // frame 1: the tail
                                {0, 0, 0}, {0, 0.2, 0}, {0, -0.05, 0},     // frame 2: the tail
                                {0, -0.03, 0}, {0, 0.2, 0}, {0, 0.1, 0}}};  // frame 3: the foot
  CHECK(share_below(tr, {{{0, 1, 2}, 0.0}}, 1.0, 1) == doctest::Approx(0.75));
  CHECK(share_below(tr, {{{0}, 0.0}}, 1.0, 1) == doctest::Approx(0.25));
  CHECK(share_below(tr, {{{1}, 0.0}}, 1.0, 1) == 0.0);
  CHECK(share_below(tr, {{{0, 1, 2}, -0.02}}, 1.0, 1) == doctest::Approx(0.5));  // a lower floor: only the tail
  CHECK(share_below(tr, {{{0, 1, 2}, 0.0}}, 2.0, 1) == doctest::Approx(0.5));    // H = 2: 0.02 H = 0.04
  // The foot against the ground, the rest against a lower floor: either kind of frame counts.
  CHECK(share_below(tr, {{{0}, 0.0}, {{1, 2}, -0.02}}, 1.0, 1) == doctest::Approx(0.75));
  CHECK(share_below(tr, {{{0}, 0.0}, {{1, 2}, -0.04}}, 1.0, 1) == doctest::Approx(0.25));
}

TEST_CASE("joints_not_below_feet: everything but what hangs under a foot (toes, claws)") {
  engine::SkeletonDesc d;  // hips -> leg -> foot -> toe -> toe_end; hips -> tail
  d.names = {"hips", "leg", "foot", "toe", "toe_end", "tail"};
  d.parents = {-1, 0, 1, 2, 3, 0};
  d.rest_offsets = {{0, 1, 0}, {0, -0.5, 0}, {0, -0.5, 0}, {0, -0.05, 0.1}, {0, 0, 0.1}, {0, 0, -0.5}};
  auto sk = engine::Skeleton::build(d);
  REQUIRE(sk);
  CHECK(joints_not_below_feet(*sk, {2}) == std::vector<int>{0, 1, 2, 5});
  CHECK(joints_not_below_feet(*sk, {4}) == std::vector<int>{0, 1, 2, 3, 4, 5});
}

TEST_CASE("nearest distances find the closest pose and ignore the query's order") {
  const auto d = nearest_distances(poses_1d({0.05, 0.5, 2.0}), poses_1d({1.0, 0.0}));
  REQUIRE(d.size() == 3);
  CHECK(d[0] == doctest::Approx(0.05));
  CHECK(d[1] == doctest::Approx(0.5));
  CHECK(d[2] == doctest::Approx(1.0));
}

TEST_CASE("precision and recall against a pose set at epsilon") {
  // Training poses at 0 and 1; retargeted at 0.05 and 0.5. At eps 0.1: one of two retargeted
  // poses is accurate, and one of two training poses (0) is covered.
  const auto pr = precision_recall(poses_1d({0.05, 0.5}), poses_1d({0.0, 1.0}), {0.1, 0.6, 0.01});
  CHECK(pr.precision[0] == doctest::Approx(0.5));
  CHECK(pr.recall[0] == doctest::Approx(0.5));
  CHECK(pr.precision[1] == doctest::Approx(1.0));
  CHECK(pr.recall[1] == doctest::Approx(1.0));  // 1 is 0.5 from 0.5
  CHECK(pr.precision[2] == 0.0);
}

TEST_CASE("root-relative poses remove the root's translation and rotation and divide by H") {
  const Chain2 c;
  const auto m = c.motion({{5, 5, 5}}, {engine::axis_angle({0, 0, 1}, engine::kPi / 2)}, {{}});
  const PoseSet s = root_relative_poses(c.sk, m, 4.0);
  REQUIRE(s.count == 1);
  REQUIRE(s.joints == 1);
  CHECK(engine::length(s.p[0] - Vec3{0.25, 0, 0}) < 1e-12);
}

TEST_CASE("joint angle error is the mean rotation angle between predicted and true joints") {
  const Chain2 c;
  const auto truth = c.motion({{0, 0, 0}}, {{}}, {{}});
  const auto pred = c.motion({{0, 0, 0}}, {{}}, {engine::axis_angle({0, 0, 1}, engine::deg_to_rad(10))});
  CHECK(joint_angle_error_deg(pred, truth) == doctest::Approx(5.0));  // (0 + 10) / 2 joints
}

TEST_CASE("position errors by hand: a bent tip, then a shifted root") {
  const Chain2 c;
  const auto truth = c.motion({{0, 0, 0}}, {{}}, {{}});
  // Tip bent 90 degrees about Z does not move the tip joint itself (it is the last joint) ...
  // so rotate the root instead: the tip goes from (1,0,0) to (0,1,0), squared distance 2.
  const auto turned = c.motion({{0, 0, 0}}, {engine::axis_angle({0, 0, 1}, engine::kPi / 2)}, {{}});
  // Root-relative removes the root rotation: no error. Global: joints (root 0, tip 2) / 2 / H^2.
  CHECK(root_relative_position_error(c.sk, turned, truth, 2.0) == doctest::Approx(0.0));
  CHECK(global_position_error(c.sk, turned, truth, 2.0) == doctest::Approx(1000.0 * 2.0 / 2 / 4));
  // A shifted root (by 1 along y) moves both joints by 1: global error 1 / H^2 x 1000.
  const auto shifted = c.motion({{0, 1, 0}}, {{}}, {{}});
  CHECK(global_position_error(c.sk, shifted, truth, 2.0) == doctest::Approx(1000.0 / 4));
  CHECK(root_relative_position_error(c.sk, shifted, truth, 2.0) == doctest::Approx(0.0));
}

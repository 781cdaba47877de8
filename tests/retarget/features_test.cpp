// Features: the round trip on a real dog clip, resampling, velocity, statistics and windows by hand.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "clip_loading.h"
#include "engine/analysis.h"
#include "engine/kinematics.h"
#include "retarget/dataset.h"
#include "retarget/features.h"

using namespace p2m;
using namespace p2m::retarget;
using engine::Vec3;

namespace {

// A two-joint skeleton (root + one child at (1,0,0)) with a chosen motion.
engine::Skeleton two_joints() {
  engine::SkeletonDesc d;
  d.names = {"root", "tip"};
  d.parents = {-1, 0};
  d.rest_offsets = {{0, 0, 0}, {1, 0, 0}};
  auto s = engine::Skeleton::build(d);
  REQUIRE(s);
  return *s;
}

engine::Motion motion_of(const engine::Skeleton& sk, double fps, const std::vector<Vec3>& root,
                         const std::vector<engine::Quat>& tip_rot) {
  engine::MotionDesc d;
  d.frame_time_s = 1.0 / fps;
  d.frame_count = static_cast<int>(root.size());
  d.joint_count = 2;
  for (size_t t = 0; t < root.size(); ++t) {
    d.local_translations.push_back(root[t]);
    d.local_translations.push_back({1, 0, 0});
    d.local_rotations.push_back({});
    d.local_rotations.push_back(tip_rot[t]);
  }
  auto m = engine::Motion::build(d, sk);
  REQUIRE(m);
  return *m;
}

double max_position_error(const engine::Skeleton& sk, const engine::Motion& a, const engine::Motion& b) {
  const auto pa = engine::clip_world_positions(sk, a), pb = engine::clip_world_positions(sk, b);
  REQUIRE(pa.size() == pb.size());
  double worst = 0;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, engine::length(pa[i] - pb[i]));
  return worst;
}

// The first `n` frames of a motion.
engine::Motion first_frames(const engine::Skeleton& sk, const engine::Motion& m, int n) {
  engine::MotionDesc d = m.desc();
  d.frame_count = n;
  d.local_translations.resize(static_cast<size_t>(n) * d.joint_count);
  d.local_rotations.resize(d.local_translations.size());
  auto cut = engine::Motion::build(std::move(d), sk);
  REQUIRE(cut);
  return *cut;
}

ClipFeatures constant_clip(int slots, int frames, float value) {
  ClipFeatures f;
  f.slots = slots;
  f.frames = frames;
  f.data.assign(static_cast<size_t>(slots) * 6 * frames, value);
  return f;
}

}  // namespace

TEST_CASE("features -> motion reproduces the FK positions of a real dog clip at its own rate") {
  const engine::Clip clip = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const double h = engine::analyze_skeleton(clip.skeleton, clip.motion).height;
  REQUIRE(h > 0);
  const ClipFeatures f = motion_features(clip.skeleton, clip.motion, clip.motion.fps());
  CHECK(f.slots == clip.skeleton.joint_count() + 1);
  CHECK(f.frames == clip.motion.frame_count());
  auto back = features_to_motion(clip.skeleton, f, clip.motion.root_translation(0));
  REQUIRE_MESSAGE(back, back.message());
  CHECK(max_position_error(clip.skeleton, clip.motion, *back) < 1e-4 * h);
}

TEST_CASE("features at 30 fps reproduce the resampled dog clip, half as many frames") {
  const engine::Clip clip = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const double h = engine::analyze_skeleton(clip.skeleton, clip.motion).height;
  const engine::Motion at30 = resample(clip.skeleton, clip.motion, 30.0);
  // 155 frames at 60 fps span 154/60 s; at 30 fps that is floor(77) + 1 = 78 frames.
  CHECK(at30.frame_count() == 78);
  const ClipFeatures f = motion_features(clip.skeleton, clip.motion);
  CHECK(f.frames == 78);
  auto back = features_to_motion(clip.skeleton, f, clip.motion.root_translation(0));
  REQUIRE(back);
  CHECK(max_position_error(clip.skeleton, at30, *back) < 1e-4 * h);
}

TEST_CASE("resampling interpolates translations linearly and rotations by slerp") {
  const auto sk = two_joints();
  const auto m = motion_of(sk, 10.0, {{0, 0, 0}, {2, 4, 0}},
                           {engine::Quat{}, engine::axis_angle({0, 0, 1}, engine::kPi / 2)});
  const engine::Motion r = resample(sk, m, 20.0);
  REQUIRE(r.frame_count() == 3);
  CHECK(engine::length(r.root_translation(1) - Vec3{1, 2, 0}) < 1e-12);
  CHECK(engine::rad_to_deg(engine::angle_between_rad(r.rotation(1, 1), engine::Quat{})) ==
        doctest::Approx(45.0));
  CHECK(engine::length(r.root_translation(2) - Vec3{2, 4, 0}) < 1e-12);
}

TEST_CASE("the velocity slot holds the root's next-frame displacement, zero on the last frame") {
  const auto sk = two_joints();
  const auto m = motion_of(sk, 30.0, {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}}, {{}, {}, {}});
  const ClipFeatures f = motion_features(sk, m);
  REQUIRE(f.slots == 3);
  CHECK(f.at(0, 2, 0) == 1.0f);
  CHECK(f.at(1, 2, 1) == 2.0f);
  for (int c = 0; c < 6; ++c) CHECK(f.at(2, 2, c) == 0.0f);
  for (int c = 3; c < 6; ++c) CHECK(f.at(0, 2, c) == 0.0f);
  // The identity in 6D is (1 0 0 0 1 0).
  CHECK(f.at(0, 0, 0) == 1.0f);
  CHECK(f.at(0, 0, 4) == 1.0f);
}

TEST_CASE("target poses have an all-zero velocity slot") {
  const auto sk = two_joints();
  const auto m = motion_of(sk, 30.0, {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}}, {{}, {}, {}});
  const ClipFeatures f = motion_features(sk, m, 30.0, false);
  for (int t = 0; t < 3; ++t)
    for (int c = 0; c < 6; ++c) CHECK(f.at(t, 2, c) == 0.0f);
}

TEST_CASE("a grounded velocity slot holds the root's height above the ground, for target poses too") {
  const auto sk = two_joints();
  // Y up, ground at y = -0.5: heights 0.5, 0.5, 2.5; the horizontal displacement stays.
  const auto m = motion_of(sk, 30.0, {{0, 0, 0}, {1, 0, 0}, {1, 2, 3}}, {{}, {}, {}});
  const RootAnchor anchor{1, -0.5};
  const ClipFeatures f = motion_features(sk, m, 30.0, true, anchor);
  CHECK(f.at(0, 2, 0) == 1.0f);
  CHECK(f.at(1, 2, 2) == 3.0f);
  CHECK(f.at(0, 2, 1) == 0.5f);
  CHECK(f.at(1, 2, 1) == 0.5f);
  CHECK(f.at(2, 2, 1) == 2.5f);
  const ClipFeatures poses = motion_features(sk, m, 30.0, false, anchor);
  CHECK(poses.at(2, 2, 1) == 2.5f);
  CHECK(poses.at(0, 2, 0) == 0.0f);
  CHECK(poses.at(1, 2, 2) == 0.0f);
  // Back: the horizontal path from the start, the height from the ground, exactly the input.
  auto back = features_to_motion(sk, f, {0, 123, 0}, anchor);
  REQUIRE(back);
  CHECK(max_position_error(sk, m, *back) < 1e-6);
}

TEST_CASE("a body frame: slot 0 holds R C^-1, the way back multiplies C again, a one-frame side faces +Z") {
  const engine::Clip clip = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const engine::Skeleton& sk = clip.skeleton;
  const int head = sk.find("Head_End");
  REQUIRE(head >= 0);
  const engine::Quat c = body_frame(sk, {first_frames(sk, clip.motion, 1)}, head, 1);
  // In a side of one pose, R C^-1 of that pose is a pure turn about Y taking +Z to the pose's forward.
  const engine::Quat d = clip.motion.rotation(0, 0) * engine::conjugate(c);
  const engine::Vec3 fwd = engine::rotate(d, {0, 0, 1});
  const engine::WorldPose w = engine::world_pose(sk, clip.motion, 0);
  engine::Vec3 want = w.positions[head] - w.positions[0];
  want.y = 0;
  want = engine::normalize(want);
  CHECK(fwd.y == doctest::Approx(0.0).scale(1.0));
  CHECK(engine::length(fwd - want) < 1e-9);
  CHECK(engine::length(engine::rotate(d, {0, 1, 0}) - engine::Vec3{0, 1, 0}) < 1e-9);
  const RootAnchor anchor{1, 3.0, c};
  const ClipFeatures f = motion_features(sk, clip.motion, clip.motion.fps(), true, anchor);
  const auto six = engine::to_6d(d);
  for (int k = 0; k < 6; ++k) CHECK(f.at(0, 0, k) == doctest::Approx(six[k]).epsilon(1e-6));
  auto back = features_to_motion(sk, f, clip.motion.root_translation(0), anchor);
  REQUIRE(back);
  CHECK(max_position_error(sk, clip.motion, *back) < 1e-3);
}

// D1_004 starts with the dog sitting (Hips -> Neck pitched ~42 deg up where standing is ~-5 deg, measured
// with tests/eval/bvh.py). Its first frame tilted every retarget of session 4's models; the body frame of
// a side must come from its standing frames, whatever order the files come in.
TEST_CASE("the body frame of a side ignores sitting frames and the order of its files") {
  const engine::Clip sits = test::load_shared_clip("dog/D1_004_KAN01_001.bvh");
  const engine::Clip walks = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const engine::Skeleton& sk = sits.skeleton;
  const int head = sk.find("Head_End");
  REQUIRE(head >= 0);
  const auto angle = [](engine::Quat a, engine::Quat b) {
    return 2 * std::acos(std::min(1.0, std::abs(engine::dot(a, b)))) * 180 / engine::kPi;
  };
  const engine::Quat walking = body_frame(sk, {walks.motion}, head, 1);
  const engine::Quat both = body_frame(sk, {sits.motion, walks.motion}, head, 1);
  const engine::Quat swapped = body_frame(sk, {walks.motion, sits.motion}, head, 1);
  const engine::Quat sitting_pose = body_frame(sk, {first_frames(sk, sits.motion, 1)}, head, 1);
  CHECK(angle(both, swapped) < 1e-3);  // degrees; only rounding differs
  CHECK(angle(both, walking) < 5.0);
  MESSAGE("walking vs both " << angle(both, walking) << " deg, sitting pose vs walking " << angle(sitting_pose, walking));
  CHECK(angle(sitting_pose, walking) > 20.0);  // the premise: one sitting frame is far off
}

TEST_CASE("a grounded up channel keeps the target's own statistics in the coupling") {
  NormStats src, dst;
  src.mean.assign(18, 0.0f);
  src.std.assign(18, 1.0f);
  dst = src;
  src.mean[12] = 4.0f;  // velocity x
  src.mean[13] = 6.0f;  // height (Y up)
  src.std[13] = 2.0f;
  dst.mean[13] = 1.5f;  // the target poses' own mean height
  dst.std[13] = 0.25f;
  couple_target_stats(src, &dst, 0.5, 1);
  CHECK(dst.mean[12] == 2.0f);
  CHECK(dst.mean[13] == 1.5f);
  CHECK(dst.std[13] == 0.25f);
}

TEST_CASE("normalization statistics are the population mean and std over all clips' frames") {
  ClipFeatures a = constant_clip(2, 2, 0.0f), b = constant_clip(2, 1, 0.0f);
  // Channel 0 takes 1, 3 (clip a) and 5 (clip b): mean 3, std sqrt((4 + 0 + 4) / 3).
  a.data[0] = 1;
  a.data[12] = 3;
  b.data[0] = 5;
  const NormStats s = compute_stats({a, b});
  CHECK(s.mean[0] == doctest::Approx(3.0));
  CHECK(s.std[0] == doctest::Approx(std::sqrt(8.0 / 3.0)));
  CHECK(s.mean[1] == 0.0f);
  CHECK(s.std[1] == 1.0f);  // constant channel: std < 1e-5 -> 1
  normalize(s, &a);
  CHECK(a.data[0] == doctest::Approx(-2.0 / std::sqrt(8.0 / 3.0)));
  denormalize(s, &a);
  CHECK(a.data[0] == doctest::Approx(1.0));
}

TEST_CASE("coupled target stats copy the source root orientation and scale its velocity") {
  NormStats src, dst;
  src.mean.assign(18, 0.0f);  // 3 slots: root, one joint, velocity
  src.std.assign(18, 1.0f);
  dst = src;
  src.mean[2] = 0.5f;
  src.std[2] = 2.0f;
  src.mean[12] = 4.0f;
  src.std[12] = 3.0f;
  dst.mean[7] = 9.0f;  // a non-root joint's stats stay the target's own
  couple_target_stats(src, &dst, 0.5);
  CHECK(dst.mean[2] == 0.5f);
  CHECK(dst.std[2] == 2.0f);
  CHECK(dst.mean[12] == 2.0f);
  CHECK(dst.std[12] == 1.5f);
  CHECK(dst.mean[7] == 9.0f);
}

TEST_CASE("windows of 64 frames at stride 1 stay inside each clip") {
  const std::vector<ClipFeatures> clips = {constant_clip(2, 100, 0), constant_clip(2, 64, 0),
                                           constant_clip(2, 63, 0)};
  const auto w = window_starts(clips, 64, 1);
  CHECK(w.size() == 37 + 1 + 0);
  CHECK(w.back().clip == 1);
  CHECK(w.back().start == 0);
  CHECK(window_starts(clips, 64, 8).size() == 5 + 1);  // starts 0, 8, ..., 32 in the first
}

TEST_CASE("copy_window lays a window out channel-major as [C, T]") {
  ClipFeatures f = constant_clip(1, 5, 0);  // 6 channels
  for (int t = 0; t < 5; ++t)
    for (int c = 0; c < 6; ++c) f.data[t * 6 + c] = static_cast<float>(10 * c + t);
  std::vector<float> w(6 * 3);
  copy_window(f, 1, 3, w.data());
  CHECK(w[0] == 1.0f);           // channel 0, t = 0 (frame 1)
  CHECK(w[2] == 3.0f);           // channel 0, t = 2 (frame 3)
  CHECK(w[1 * 3 + 0] == 11.0f);  // channel 1, frame 1
}

TEST_CASE("shuffled pose windows use every pose once when the set fills whole windows") {
  ClipFeatures f = constant_clip(1, 130, 0);
  for (int t = 0; t < 130; ++t) f.data[t * 6] = static_cast<float>(t);
  std::vector<float> out;
  REQUIRE(shuffled_pose_windows({f}, 64, 7, &out) == 2);
  std::map<float, int> seen;
  for (int w = 0; w < 2; ++w)
    for (int t = 0; t < 64; ++t) ++seen[out[w * 6 * 64 + t]];
  CHECK(seen.size() == 128);  // 128 distinct poses, none twice; the remainder of 2 dropped
  bool shuffled = false;
  for (int t = 1; t < 64; ++t) shuffled |= out[t] < out[t - 1];
  CHECK(shuffled);
  std::vector<float> again;
  shuffled_pose_windows({f}, 64, 7, &again);
  CHECK(again == out);
}

TEST_CASE("a pose set smaller than a window is cycled to fill one window") {
  ClipFeatures f = constant_clip(1, 10, 0);
  for (int t = 0; t < 10; ++t) f.data[t * 6] = static_cast<float>(t);
  std::vector<float> out;
  REQUIRE(shuffled_pose_windows({f}, 64, 1, &out) == 1);
  std::map<float, int> seen;
  for (int t = 0; t < 64; ++t) ++seen[out[t]];
  CHECK(seen.size() == 10);
  for (const auto& [pose, n] : seen) CHECK((n == 6 || n == 7));
}

TEST_CASE("constant joints are the dog's End Sites, never a moving joint") {
  const engine::Clip clip = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const ConstantJoints cj = constant_joints({motion_features(clip.skeleton, clip.motion)});
  int sites = 0;
  for (int j = 0; j < clip.skeleton.joint_count(); ++j) sites += clip.skeleton.is_end_site(j) ? 1 : 0;
  CHECK(sites == 6);
  for (int j : cj.joints) CHECK(clip.skeleton.is_end_site(j));
  CHECK(cj.joints.size() >= 6);
  CHECK(std::find(cj.joints.begin(), cj.joints.end(), 0) == cj.joints.end());
}

TEST_CASE("features_to_motion rejects features of another skeleton") {
  const auto sk = two_joints();
  auto r = features_to_motion(sk, constant_clip(5, 2, 0), {});
  REQUIRE_FALSE(r);
  CHECK(r.message().find("slot count") != std::string::npos);
}

// The training batches turn each source window about the up axis (dataset.h turn_window). Independent
// expectation: the features of the same clip turned in world space (root rotation and path premultiplied).
TEST_CASE("turning a normalized window equals the features of the clip recorded facing elsewhere") {
  const engine::Clip clip = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const engine::Skeleton& sk = clip.skeleton;
  const RootAnchor anchor{1, 2.5, engine::normalize(engine::Quat{0.9, 0.1, 0.3, -0.2})};
  const double angle = 2.2;
  ClipFeatures a = motion_features(sk, clip.motion, 30, true, anchor);
  ClipFeatures b = motion_features(sk, test::turned_about_up(sk, clip.motion, angle), 30, true, anchor);
  const NormStats stats = compute_stats({a, b});
  normalize(stats, &a);
  normalize(stats, &b);
  const int c = a.channels(), frames = 64;
  std::vector<float> window(static_cast<size_t>(c) * frames), want(window.size());
  copy_window(a, 10, frames, window.data());
  copy_window(b, 10, frames, want.data());
  turn_window(window.data(), c, frames, angle, 1, stats.mean.data(), stats.std.data());
  double worst = 0;
  for (size_t k = 0; k < window.size(); ++k) worst = std::max(worst, double(std::abs(window[k] - want[k])));
  CHECK(worst < 1e-3);
  // Only the root and velocity slots change: a joint's local rotation is the same.
  std::vector<float> joint(window.size());
  copy_window(a, 10, frames, joint.data());
  CHECK(joint[static_cast<size_t>(6 * 3) * frames + 5] == window[static_cast<size_t>(6 * 3) * frames + 5]);
}

// Skeleton analysis on a hand-built quadruped whose chains, lengths and feet are known.
#include <doctest/doctest.h>

#include <algorithm>

#include "engine/analysis.h"
#include "engine/bvh_reader.h"
#include "tests/test_paths.h"

using namespace p2m::engine;

namespace {

// A box dog, Y-up, facing +X: root(0) at height 10; spine(1) forward 8; head chain up and forward;
// four 2-bone legs straight down to the ground; a 2-bone tail going back.
SkeletonDesc box_dog() {
  SkeletonDesc d;
  auto add = [&](const char* name, int parent, Vec3 offset) {
    d.names.push_back(name);
    d.parents.push_back(parent);
    d.rest_offsets.push_back(offset);
    return static_cast<int>(d.names.size()) - 1;
  };
  const int root = add("root", -1, {0, 10, 0});
  const int spine = add("spine", root, {8, 0, 0});
  const int neck = add("neck", spine, {1, 3, 0});
  add("head", neck, {2, 1, 0});  // leaf 3
  for (int side : {1, -1}) {
    const int a = add(side > 0 ? "fl_up" : "fr_up", spine, {0, 0, 2.0 * side});
    const int b = add(side > 0 ? "fl_lo" : "fr_lo", a, {0, -5, 0});
    add(side > 0 ? "fl_foot" : "fr_foot", b, {0, -5, 0});
  }
  for (int side : {1, -1}) {
    const int a = add(side > 0 ? "hl_up" : "hr_up", root, {0, 0, 2.0 * side});
    const int b = add(side > 0 ? "hl_lo" : "hr_lo", a, {0, -5, 0});
    add(side > 0 ? "hl_foot" : "hr_foot", b, {0, -5, 0});
  }
  const int t = add("tail", root, {-3, 1, 0});
  add("tail_tip", t, {-3, 1, 0});
  return d;
}

Motion still_motion(const Skeleton& sk, int frames, Vec3 root_step, double fps) {
  MotionDesc m;
  m.frame_count = frames;
  m.joint_count = sk.joint_count();
  m.frame_time_s = 1.0 / fps;
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < sk.joint_count(); ++j) {
      m.local_translations.push_back(j == 0 ? sk.rest_offset(0) + root_step * f : sk.rest_offset(j));
      m.local_rotations.push_back(Quat{});
    }
  return *Motion::build(m, sk);
}

}  // namespace

TEST_CASE("chains split at the root and at branching joints") {
  const Skeleton sk = *Skeleton::build(box_dog());
  const auto a = analyze_skeleton(sk, Motion::rest_pose(sk));
  // root: spine, hl, hr, tail (4 chains); spine branches: neck-head, fl, fr (3 chains).
  REQUIRE(a.chains.size() == 7);
  CHECK(a.chains[0].start == 0);
  CHECK(a.chains[0].joints == std::vector<int>{1});  // spine ends at the branching joint
  CHECK_FALSE(a.chains[0].ends_at_leaf);
  const int fl_up = sk.find("fl_up");
  bool found = false;
  for (const auto& c : a.chains)
    if (c.joints.front() == fl_up) {
      found = true;
      CHECK(c.start == 1);
      CHECK(c.joints.size() == 3);
      CHECK(c.ends_at_leaf);
    }
  CHECK(found);
}

TEST_CASE("feet are the four ground-touching leaves; chain lengths and height by hand") {
  const Skeleton sk = *Skeleton::build(box_dog());
  const auto a = analyze_skeleton(sk, Motion::rest_pose(sk));
  CHECK(a.up == UpAxis::Y);
  std::vector<std::string> feet;
  for (int f : a.feet) feet.push_back(sk.name(f));
  std::sort(feet.begin(), feet.end());
  CHECK(feet == std::vector<std::string>{"fl_foot", "fr_foot", "hl_foot", "hr_foot"});
  CHECK(a.end_effectors.size() == 6);
  // h(fl_foot) = |spine| + |fl_up| + |fl_lo| = 8 + 2 + 5 (its own 5 excluded).
  CHECK(a.chain_length[sk.find("fl_foot")] == doctest::Approx(15));
  CHECK(a.chain_length[sk.find("hl_foot")] == doctest::Approx(7));
  // head is the highest leaf: h = 8 + |(1,3,0)| = 8 + sqrt(10).
  CHECK(a.chain_length[sk.find("head")] == doctest::Approx(8 + std::sqrt(10.0)));
  // H takes the shortest foot chain (the hind leg), not the front leg that runs along the spine.
  CHECK(a.height == doctest::Approx(7 + 8 + std::sqrt(10.0)));
}

TEST_CASE("a Z-up skeleton is detected as Z-up") {
  SkeletonDesc d = box_dog();
  for (auto& o : d.rest_offsets) o = Vec3{o.x, -o.z, o.y};  // rotate +90 degrees about X: Y-up -> Z-up
  const Skeleton sk = *Skeleton::build(d);
  CHECK(analyze_skeleton(sk, Motion::rest_pose(sk)).up == UpAxis::Z);
}

TEST_CASE("contact labels follow the velocity rule at the training rate") {
  const Skeleton sk = *Skeleton::build(box_dog());
  const auto a = analyze_skeleton(sk, Motion::rest_pose(sk));
  const double H = a.height;
  // At 60 fps a step of 0.002 H per frame is 0.004 H per 1/30 s: above epsilon = 0.003.
  const Motion moving = still_motion(sk, 5, {0.002 * H, 0, 0}, 60.0);
  auto c = foot_contacts(sk, moving, a.feet, H);
  CHECK(std::count(c.begin(), c.end(), 1) == 0);
  // 0.001 H per frame at 60 fps is 0.002 H per 1/30 s: in contact, except frame 0.
  const Motion slow = still_motion(sk, 5, {0.001 * H, 0, 0}, 60.0);
  c = foot_contacts(sk, slow, a.feet, H);
  for (size_t k = 0; k < a.feet.size(); ++k) {
    CHECK(c[k] == 0);
    for (int f = 1; f < 5; ++f) CHECK(c[f * a.feet.size() + k] == 1);
  }
}

TEST_CASE("root trajectory drops the up component") {
  const Skeleton sk = *Skeleton::build(box_dog());
  const Motion m = still_motion(sk, 3, {1, 0.5, 2}, 30);
  const auto t = root_trajectory(m, UpAxis::Y);
  CHECK(t[2].x == doctest::Approx(2));
  CHECK(t[2].y == 0);
  CHECK(t[2].z == doctest::Approx(4));
}

TEST_CASE("every MANN dog clip finds the same four paws and the same height") {
  const char* clips[] = {"D1_004_KAN01_001", "D1_007_KAN01_001", "D1_008_KAN01_001", "D1_009_KAN01_002",
                         "D1_010_KAN01_002", "D1_010_KAN01_004", "D1_053_KAN01_002", "D1_ex03_KAN02_012"};
  // Hind leg h = |LeftUpLeg| + |LeftLeg| + |LeftFoot| from the file's offsets; head h = |Spine1| +
  // |Neck| + |Head| (Spine is a zero offset): read off the HIERARCHY by hand. The right hip's
  // offset (5.98425, -7.66598, -4.78879) is the shorter of the two hind legs.
  const double hind = std::sqrt(5.98425 * 5.98425 + 7.66598 * 7.66598 + 4.78879 * 4.78879) + 16 + 18;
  const double head = 19 + std::sqrt(22.5 * 22.5 + 0.6 * 0.6) + std::sqrt(14 * 14 + 0.0308777 * 0.0308777);
  for (const std::string name : clips) {
    auto clip = read_bvh_file(p2m::test::shared_data("dog/" + name + ".bvh"));
    REQUIRE_MESSAGE(clip, clip.message());
    const auto a = analyze_skeleton(clip->skeleton, clip->motion);
    std::vector<std::string> feet;
    for (int f : a.feet) feet.push_back(clip->skeleton.name(f));
    std::sort(feet.begin(), feet.end());
    const std::vector<std::string> paws = {"LeftFoot_End", "LeftHand_End", "RightFoot_End", "RightHand_End"};
    CHECK_MESSAGE(feet == paws, name);
    CHECK_MESSAGE(a.up == UpAxis::Y, name);
    CHECK_MESSAGE(a.units_guess == "cm", name);
    CHECK_MESSAGE(a.height == doctest::Approx(hind + head).epsilon(1e-9), name);
  }
}

// Differentiable FK against engine/kinematics.h on a real MANN dog frame, and the root translation.
#include <doctest/doctest.h>

#include <cmath>

#include "engine/bvh_reader.h"
#include "engine/kinematics.h"
#include "retarget/fk_torch.h"
#include "retarget/nn/ops.h"
#include "tests/test_paths.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

// Features [1, (J + 1) * 6, T] of frames [first, first + T) with a zero velocity slot.
nn::Tensor features_of(const engine::Clip& clip, int first, int t) {
  const int j = clip.skeleton.joint_count();
  nn::Tensor f = nn::Tensor::zeros(nn::Shape{1, (j + 1) * 6, t});
  for (int k = 0; k < t; ++k)
    for (int q = 0; q < j; ++q) {
      const auto six = engine::to_6d(clip.motion.rotation(first + k, q));
      for (int c = 0; c < 6; ++c) f.data()[(q * 6 + c) * t + k] = static_cast<float>(six[c]);
    }
  return f;
}

FkSkeleton fk_skeleton(const engine::Skeleton& s) {
  FkSkeleton k;
  k.parents = s.parents();
  for (int j = 0; j < s.joint_count(); ++j) {
    const engine::Vec3 o = s.rest_offset(j);
    k.offsets.insert(k.offsets.end(), {float(o.x), float(o.y), float(o.z)});
    k.end_effectors.push_back(j);
  }
  return k;
}

}  // namespace

TEST_CASE("differentiable FK matches engine FK on a real dog frame (root-relative, global rotation)") {
  auto clip = engine::read_bvh_file(test::shared_data("dog/D1_010_KAN01_002.bvh"));
  REQUIRE_MESSAGE(clip, clip.message());
  const int frame = std::min(40, clip->motion.frame_count() - 1);
  const FkSkeleton sk = fk_skeleton(clip->skeleton);
  EndEffectorPositions p = end_effector_positions(features_of(*clip, frame, 1), sk);
  const engine::WorldPose wp = engine::world_pose(clip->skeleton, clip->motion, frame);
  const int j = clip->skeleton.joint_count();
  REQUIRE(p.global.shape() == nn::Shape{1, 1, j, 3});
  double scale = 0;
  for (int q = 0; q < j; ++q) scale = std::max(scale, engine::length(wp.positions[q] - wp.positions[0]));
  REQUIRE(scale > 1.0);
  // Frame 0 of a window sits at offset_0; the engine's root is at the clip's root translation.
  for (int q = 0; q < j; ++q) {
    const engine::Vec3 want = wp.positions[q] - wp.positions[0];
    for (int a = 0; a < 3; ++a) {
      const float got = p.global.data()[q * 3 + a] - sk.offsets[a];
      CHECK_MESSAGE(std::fabs(got - want[a]) < 1e-4 * scale, "joint " << q << " axis " << a << ": " << got << " vs " << want[a]);
    }
  }
}

TEST_CASE("root-frame FK undoes the root rotation of the real frame") {
  auto clip = engine::read_bvh_file(test::shared_data("dog/D1_010_KAN01_002.bvh"));
  REQUIRE_MESSAGE(clip, clip.message());
  const FkSkeleton sk = fk_skeleton(clip->skeleton);
  EndEffectorPositions p = end_effector_positions(features_of(*clip, 10, 1), sk);
  const engine::WorldPose wp = engine::world_pose(clip->skeleton, clip->motion, 10);
  const engine::Quat inv = engine::conjugate(wp.rotations[0]);
  for (int q = 1; q < clip->skeleton.joint_count(); ++q) {
    const engine::Vec3 want = engine::rotate(inv, wp.positions[q] - wp.positions[0]);
    for (int a = 0; a < 3; ++a)
      CHECK(p.root_frame.data()[q * 3 + a] - sk.offsets[a] == doctest::Approx(want[a]).epsilon(1e-4).scale(100.0));
  }
}

TEST_CASE("the root translation at frame t is the denormalised velocity summed over frames before t") {
  FkSkeleton sk;
  sk.parents = {-1, 0};
  sk.offsets = {1, 2, 3, 0, 1, 0};
  sk.end_effectors = {0, 1};
  const int t = 3;
  nn::Tensor f = nn::Tensor::zeros(nn::Shape{1, 18, t});
  for (int k = 0; k < t; ++k) {
    f.data()[0 * t + k] = 1;  // identity 6D on both joints: rows (1 0 0), (0 1 0)
    f.data()[4 * t + k] = 1;
    f.data()[6 * t + k] = 1;
    f.data()[10 * t + k] = 1;
  }
  // Normalised velocity vx = k + 1; stats mean 0.5, std 2 on that channel -> denormalised 2k + 2.5.
  for (int k = 0; k < t; ++k) f.data()[12 * t + k] = float(k + 1);
  nn::Tensor mean = nn::Tensor::zeros(nn::Shape{18}), std = nn::Tensor::ones(nn::Shape{18});
  mean.data()[12] = 0.5f;
  std.data()[12] = 2.0f;
  EndEffectorPositions p = end_effector_positions(denormalise(f, mean, std), sk);
  const float want_x[3] = {0.0f, 2.5f, 2.5f + 4.5f};
  for (int k = 0; k < t; ++k) {
    CHECK(p.global.data()[(k * 2 + 0) * 3 + 0] == doctest::Approx(1.0f + want_x[k]));
    CHECK(p.global.data()[(k * 2 + 1) * 3 + 1] == doctest::Approx(3.0f));  // 2 + 1 along y, no rotation
    CHECK(p.root_frame.data()[(k * 2 + 1) * 3 + 0] == doctest::Approx(1.0f));  // no translation
  }
}

TEST_CASE("chain lengths skip the root's and the end-effector's own offsets") {
  FkSkeleton sk;
  sk.parents = {-1, 0, 1, 2};
  sk.offsets = {5, 5, 5, 0, 3, 4, 0, 0, 2, 7, 0, 0};
  sk.end_effectors = {3, 1};
  const auto h = chain_lengths(sk);
  CHECK(h[0] == doctest::Approx(5.0f + 2.0f));  // bones 1 and 2
  CHECK(h[1] == doctest::Approx(0.0f));
  const auto r = rest_positions(sk);
  CHECK(r[0] == doctest::Approx(12.0f));
  CHECK(r[1] == doctest::Approx(8.0f));
  CHECK(r[2] == doctest::Approx(11.0f));
}

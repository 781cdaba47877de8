// Differentiable FK against engine/kinematics.h on a real MANN dog frame, and the root translation.
#include <doctest/doctest.h>

#include <cmath>

#include "engine/bvh_reader.h"
#include "engine/kinematics.h"
#include "retarget/fk_tensor.h"
#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"
#include "tests/nn/gradcheck.h"
#include "tests/reference_skeletons.h"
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

// The same FK as a composition of tape ops, joint by joint (what the fused op replaced): an
// independent implementation of values and gradients.
EndEffectorPositions composed_fk(const nn::Tensor& features, const FkSkeleton& sk) {
  const int b = features.dim(0), t = features.dim(2), j = static_cast<int>(sk.parents.size()), n = b * t;
  nn::Tensor m = nn::permute(nn::reshape(features, nn::Shape{b, j + 1, 6, t}), {0, 3, 1, 2});
  nn::Tensor rot = rotation_from_6d(nn::reshape(nn::slice(m, 2, 0, j), nn::Shape{n, j, 6}));
  nn::Tensor vel = nn::reshape(nn::slice(nn::slice(m, 2, j, j + 1), 3, 0, 3), nn::Shape{b, t, 3});
  auto offset = [&](int k) {
    return nn::Tensor::from(nn::Shape{3, 1}, {sk.offsets[3 * k], sk.offsets[3 * k + 1], sk.offsets[3 * k + 2]});
  };
  std::vector<nn::Tensor> g(j), q(j);
  q[0] = nn::expand(offset(0), nn::Shape{n, 3, 1});
  for (int k = 1; k < j; ++k) {
    const int p = sk.parents[k];
    nn::Tensor r = nn::reshape(nn::slice(rot, 1, k, k + 1), nn::Shape{n, 3, 3});
    q[k] = nn::add(q[p], g[p].defined() ? nn::matmul(g[p], offset(k)) : offset(k));
    g[k] = g[p].defined() ? nn::matmul(g[p], r) : r;
  }
  std::vector<nn::Tensor> picked;
  for (int e : sk.end_effectors) picked.push_back(q[e]);
  const int e = static_cast<int>(picked.size());
  nn::Tensor local = nn::concat(picked, 2);  // [N, 3, E]
  nn::Tensor r0 = nn::reshape(nn::slice(rot, 1, 0, 1), nn::Shape{n, 3, 3});
  nn::Tensor root = nn::reshape(nn::sub(nn::cumsum(vel, 1), vel), nn::Shape{n, 3, 1});
  nn::Tensor global = nn::add(nn::add(nn::matmul(r0, nn::sub(local, offset(0))), offset(0)), root);
  EndEffectorPositions out;
  out.root_frame = nn::reshape(nn::transpose(local, 1, 2), nn::Shape{b, t, e, 3});
  out.global = nn::reshape(nn::transpose(global, 1, 2), nn::Shape{b, t, e, 3});
  return out;
}

nn::Tensor both_outputs(const EndEffectorPositions& p) {
  return nn::concat({nn::reshape(p.root_frame, nn::Shape{static_cast<int>(p.root_frame.numel())}),
                     nn::reshape(p.global, nn::Shape{static_cast<int>(p.global.numel())})}, 0);
}

// A branching skeleton with an end-effector in the middle of a chain and one on the root's child.
FkSkeleton branching_skeleton(nn::Rng& rng) {
  FkSkeleton sk;
  sk.parents = {-1, 0, 1, 2, 1, 4, 0, 6};
  for (size_t k = 0; k < 3 * sk.parents.size(); ++k) sk.offsets.push_back(rng.uniform(-2.0f, 2.0f));
  sk.end_effectors = {3, 5, 2, 6};  // joint 7 is on no chain
  return sk;
}

}  // namespace

TEST_CASE("fused FK: gradient matches finite differences (branching chains, root rotation, velocity slot)") {
  nn::Rng rng(41);
  const FkSkeleton sk = branching_skeleton(rng);
  const int c = (static_cast<int>(sk.parents.size()) + 1) * 6;
  nn::test::CheckOptions o;
  o.second_order = false;
  o.max_elements = 200;
  o.h = 1e-3f;
  o.rtol = 1e-2;
  o.atol = 1e-3;
  nn::test::check_gradients("end_effector_positions", [&sk](const std::vector<nn::Tensor>& x) {
    return both_outputs(end_effector_positions(x[0], sk));
  }, {nn::test::random_tensor(nn::Shape{2, c, 3}, rng)}, o);
}

TEST_CASE("fused FK equals the joint-by-joint composition of tape ops, values and gradients (T.rex-like skeleton)") {
  nn::Rng rng(43);
  FkSkeleton sk;
  sk.parents.assign(test::kTrexParents.begin(), test::kTrexParents.end() - 1);  // without the velocity node
  for (size_t k = 0; k < 3 * sk.parents.size(); ++k) sk.offsets.push_back(10.0f * rng.normal());
  sk.end_effectors = {7, 11, 15, 19, 23};
  const int c = (static_cast<int>(sk.parents.size()) + 1) * 6;
  nn::Tensor x = nn::test::random_tensor(nn::Shape{3, c, 20}, rng);
  x.set_requires_grad(true);
  nn::Tensor fused = both_outputs(end_effector_positions(x, sk));
  nn::Tensor composed = both_outputs(composed_fk(x, sk));
  REQUIRE(fused.shape() == composed.shape());
  double scale = 0;
  for (int64_t i = 0; i < composed.numel(); ++i) scale = std::max(scale, double(std::fabs(composed.data()[i])));
  for (int64_t i = 0; i < fused.numel(); ++i) REQUIRE(fused.data()[i] == doctest::Approx(composed.data()[i]).scale(scale).epsilon(1e-5));
  nn::Tensor w = nn::test::random_tensor(fused.shape(), rng);
  nn::Tensor g_fused = nn::grad({fused}, {x}, false, {w})[0];
  nn::Tensor g_composed = nn::grad({composed}, {x}, false, {w})[0];
  double gscale = 0;
  for (int64_t i = 0; i < g_composed.numel(); ++i) gscale = std::max(gscale, double(std::fabs(g_composed.data()[i])));
  REQUIRE(gscale > 0);
  for (int64_t i = 0; i < g_fused.numel(); ++i)
    REQUIRE(g_fused.data()[i] == doctest::Approx(g_composed.data()[i]).scale(gscale).epsilon(1e-4));
}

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

TEST_CASE("with a body frame C, FK of slot 0 = R C^-1 gives the global positions of R, root-frame ones turned by C") {
  auto clip = engine::read_bvh_file(test::shared_data("dog/D1_010_KAN01_002.bvh"));
  REQUIRE_MESSAGE(clip, clip.message());
  const int frame = std::min(40, clip->motion.frame_count() - 1);
  const FkSkeleton plain = fk_skeleton(clip->skeleton);
  const nn::Tensor f = features_of(*clip, frame, 1);
  const EndEffectorPositions want = end_effector_positions(f, plain);
  const engine::Quat c = engine::normalize(engine::axis_angle({0, 1, 0}, 1.1) * engine::axis_angle({1, 0, 0}, -0.4));
  FkSkeleton framed = plain;
  const engine::Mat3 cm = engine::to_matrix(c);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) framed.root_frame.push_back(static_cast<float>(cm[r][k]));
  nn::Tensor g = f.clone();
  const auto six = engine::to_6d(clip->motion.rotation(frame, 0) * engine::conjugate(c));
  for (int k = 0; k < 6; ++k) g.data()[k] = static_cast<float>(six[k]);
  const EndEffectorPositions got = end_effector_positions(g, framed);
  const int j = clip->skeleton.joint_count();
  const engine::Vec3 o{plain.offsets[0], plain.offsets[1], plain.offsets[2]};
  for (int q = 0; q < j; ++q) {
    const engine::Vec3 rf{want.root_frame.data()[q * 3], want.root_frame.data()[q * 3 + 1], want.root_frame.data()[q * 3 + 2]};
    const engine::Vec3 turned = o + engine::rotate(c, rf - o);
    for (int a = 0; a < 3; ++a) {
      CHECK(got.global.data()[q * 3 + a] == doctest::Approx(want.global.data()[q * 3 + a]).scale(100.0).epsilon(1e-4));
      CHECK(got.root_frame.data()[q * 3 + a] == doctest::Approx(turned[a]).scale(100.0).epsilon(1e-4));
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

TEST_CASE("the root translation at frame t is the denormalized velocity summed over frames before t") {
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
  // Normalized velocity vx = k + 1; stats mean 0.5, std 2 on that channel -> denormalized 2k + 2.5.
  for (int k = 0; k < t; ++k) f.data()[12 * t + k] = float(k + 1);
  nn::Tensor mean = nn::Tensor::zeros(nn::Shape{18}), std = nn::Tensor::ones(nn::Shape{18});
  mean.data()[12] = 0.5f;
  std.data()[12] = 2.0f;
  EndEffectorPositions p = end_effector_positions(denormalize(f, mean, std), sk);
  const float want_x[3] = {0.0f, 2.5f, 2.5f + 4.5f};
  for (int k = 0; k < t; ++k) {
    CHECK(p.global.data()[(k * 2 + 0) * 3 + 0] == doctest::Approx(1.0f + want_x[k]));
    CHECK(p.global.data()[(k * 2 + 1) * 3 + 1] == doctest::Approx(3.0f));  // 2 + 1 along y, no rotation
    CHECK(p.root_frame.data()[(k * 2 + 1) * 3 + 0] == doctest::Approx(1.0f));  // no translation
  }
}

TEST_CASE("with a grounded root the up coordinate of the global positions is the height channel, not a sum") {
  FkSkeleton sk;
  sk.parents = {-1, 0};
  sk.offsets = {1, 2, 3, 0, -1.5f, 0};  // the foot hangs 1.5 below the root
  sk.end_effectors = {0, 1};
  sk.up_axis = 1;
  const int t = 3;
  nn::Tensor f = nn::Tensor::zeros(nn::Shape{1, 18, t});
  for (int k = 0; k < t; ++k) {
    f.data()[0 * t + k] = 1;
    f.data()[4 * t + k] = 1;
    f.data()[6 * t + k] = 1;
    f.data()[10 * t + k] = 1;
    f.data()[12 * t + k] = 1.0f;              // vx 1 per frame: summed
    f.data()[13 * t + k] = float(2 + k);      // heights 2, 3, 4 above the ground: taken as they are
  }
  EndEffectorPositions p = end_effector_positions(f, sk);
  for (int k = 0; k < t; ++k) {
    CHECK(p.global.data()[(k * 2 + 0) * 3 + 0] == doctest::Approx(1.0f + k));
    CHECK(p.global.data()[(k * 2 + 0) * 3 + 1] == doctest::Approx(2.0f + k));  // the root at its height
    CHECK(p.global.data()[(k * 2 + 1) * 3 + 1] == doctest::Approx(0.5f + k));  // the foot 1.5 below it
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

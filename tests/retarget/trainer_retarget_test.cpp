// Retargeting with a (briefly) trained model: any clip length, output on the target's original skeleton,
// dropped joints at rest, and clear refusals of clips and poses that do not fit the model.
#include <doctest/doctest.h>

#include <algorithm>

#include "engine/analysis.h"
#include "engine/kinematics.h"
#include "retarget/evaluation.h"
#include "retarget/retarget_clip.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

Trainer& trained() { return test::trained_tiny(); }

// The largest distance, over frames, between a kept joint in the reduced motion and the same joint in
// its expansion onto the original skeleton.
double worst_kept_joint_gap(const ReducedSkeleton& red, const engine::Motion& reduced, const engine::Skeleton& original,
                            const engine::Motion& full) {
  const auto a = engine::clip_world_positions(red.skeleton, reduced);
  const auto b = engine::clip_world_positions(original, full);
  const int rn = red.skeleton.joint_count(), n = original.joint_count();
  double worst = 0;
  for (int f = 0; f < reduced.frame_count(); ++f)
    for (int r = 0; r < rn; ++r) worst = std::max(worst, engine::length(a[f * rn + r] - b[f * n + red.original_of[r]]));
  return worst;
}

// A target clip paired with the MANN dog, for the expansion tests.
struct PairedTarget {
  engine::Clip clip;
  Pairing pairing;
};
PairedTarget paired_with_dog(const std::string& target_file) {
  const engine::Clip dog = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  PairedTarget t{test::load_shared_clip(target_file), {}};
  auto p = pair_skeletons(dog.skeleton, dog.motion, t.clip.skeleton, t.clip.motion);
  REQUIRE_MESSAGE(p, p.message());
  t.pairing = std::move(*p);
  return t;
}

engine::Clip first_frames(const engine::Clip& c, int n) {
  engine::MotionDesc d = c.motion.desc();
  const int j = d.joint_count;
  d.frame_count = n;
  d.local_translations.resize(static_cast<size_t>(n) * j);
  d.local_rotations.resize(static_cast<size_t>(n) * j);
  auto m = engine::Motion::build(d, c.skeleton);
  REQUIRE(m);
  engine::Clip out = c;
  out.motion = *m;
  return out;
}

}  // namespace

TEST_CASE("retarget writes the target's original skeleton at the training rate") {
  const engine::Clip dog = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  auto out = trained().retarget(dog);
  REQUIRE_MESSAGE(out, out.message());
  const engine::Clip trex = test::sample_clip("trex_poses.bvh");
  CHECK(out->skeleton.names() == trex.skeleton.names());
  CHECK(out->skeleton.parents() == trex.skeleton.parents());
  CHECK(out->motion.fps() == doctest::Approx(30.0));
  CHECK(out->motion.frame_count() == 78);  // 154 frame times at 60 fps = 2.5667 s -> floor(77.0) + 1
  for (int j = 1; j < out->skeleton.joint_count(); ++j) {  // rest offsets kept on every non-root joint
    const engine::Vec3 d = out->motion.translation(10, j) - trex.skeleton.rest_offset(j);
    CHECK(engine::length(d) < 1e-9);
  }
}

TEST_CASE("retarget takes clips of any length, shorter or longer than a window, odd or even") {
  const engine::Clip dog = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  for (int n : {3, 17, 40, 155}) {
    CAPTURE(n);
    auto out = trained().retarget(first_frames(dog, n));
    REQUIRE_MESSAGE(out, out.message());
    const int expected = static_cast<int>((n - 1) / 60.0 * 30.0 + 1e-6) + 1;
    CHECK(out->motion.frame_count() == expected);
  }
}

TEST_CASE("a retargeted clip states the target's up axis") {
  auto out = trained().retarget(test::load_shared_clip("dog/D1_010_KAN01_002.bvh"));
  REQUIRE_MESSAGE(out, out.message());
  REQUIRE(out->up.has_value());
  CHECK(*out->up == trained().pairing().target.up);
}

TEST_CASE("retarget refuses a clip whose skeleton is not the model's source and names the joint") {
  const engine::Clip trex = test::sample_clip("trex_poses.bvh");
  auto out = trained().retarget(trex);
  REQUIRE_FALSE(out);
  CHECK(out.message().find("the skeleton is not the model's source skeleton") != std::string::npos);
  CHECK(out.message().find(trex.source) == 0);
}

TEST_CASE("expanding a reduced motion keeps the kept joints' world positions and drops the rest to rest") {
  // The Fox loses its two armature joints above the hip; its reduced motion must land on them unchanged.
  const engine::Clip dog = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const engine::Clip fox = test::load_shared_clip("gltf/Fox.glb");
  auto p = pair_skeletons(dog.skeleton, dog.motion, fox.skeleton, fox.motion);
  REQUIRE_MESSAGE(p, p.message());
  const ReducedSkeleton& red = p->target.reduced;
  const engine::Motion reduced = reduce_motion(red, fox.skeleton, fox.motion);
  const engine::Motion full = expand_to_original(red, fox.skeleton, reduced);
  CHECK(worst_kept_joint_gap(red, reduced, fox.skeleton, full) < 1e-6 * p->target.height);
  for (int j = 0; j < fox.skeleton.joint_count(); ++j)
    if (red.reduced_of[j] < 0) {
      const engine::Quat q = full.rotation(5, j), rest = fox.skeleton.rest_rotation(j);
      CHECK(std::fabs(engine::dot(q, rest)) == doctest::Approx(1.0));
    }
}

TEST_CASE("a file root on the ground stays on the ground, under the body and turned with its heading only") {
  // The Fox's _rootJoint stands on the ground 41 cm below its hip (b_Hip_01, the reduced root), as in the
  // asset's own animations. A reduced motion that travels and turns must leave it at its rest height, at
  // the rest pose's horizontal distance from the hip, turned about the up axis only, and every kept joint
  // where the reduced motion puts it (the hip takes the height and tilt as its own translation).
  const PairedTarget paired = paired_with_dog("gltf/Fox.glb");
  const ReducedSkeleton& red = paired.pairing.target.reduced;
  const engine::Skeleton& sk = paired.clip.skeleton;
  const int hip = red.original_of[0];
  REQUIRE(sk.parent(hip) >= 0);
  REQUIRE(sk.parent(0) < 0);
  CHECK(body_joint(red, sk) == hip);
  const engine::Motion still = reduce_motion(red, sk, paired.clip.motion);
  engine::MotionDesc d = still.desc();
  const engine::Vec3 up{0, 1, 0};
  for (int f = 0; f < d.frame_count; ++f) {
    const engine::Quat turn = engine::axis_angle(up, 0.3 * f);  // 17 degrees a frame
    const size_t root = static_cast<size_t>(f) * d.joint_count;
    d.local_rotations[root] = engine::normalize(turn * d.local_rotations[root]);
    d.local_translations[root] = engine::rotate(turn, d.local_translations[root]) + engine::Vec3{3.0 * f, -0.5 * f, 2.0 * f};
  }
  auto turning = engine::Motion::build(d, red.skeleton, "test");
  REQUIRE_MESSAGE(turning, turning.message());
  const engine::Motion full = expand_to_original(red, sk, *turning);
  CHECK(worst_kept_joint_gap(red, *turning, sk, full) < 1e-5 * paired.pairing.target.height);
  // Read back without a format that states it (a BVH), the result is still judged Y-up.
  CHECK(engine::analyze_skeleton(sk, full).up == engine::UpAxis::Y);
  const engine::WorldPose rest = engine::world_pose(sk, engine::Motion::rest_pose(sk), 0);
  const auto flat = [&](engine::Vec3 v) { return v - up * engine::dot(v, up); };
  const double rest_gap = engine::length(flat(rest.positions[hip] - rest.positions[0]));
  for (int f = 0; f < full.frame_count(); ++f) {
    CAPTURE(f);
    const engine::WorldPose w = engine::world_pose(sk, full, f);
    CHECK(engine::dot(w.positions[0], up) == doctest::Approx(engine::dot(rest.positions[0], up)).epsilon(1e-9));
    CHECK(engine::length(flat(w.positions[hip] - w.positions[0])) == doctest::Approx(rest_gap).epsilon(1e-6));
    const engine::Quat delta = engine::normalize(w.rotations[0] * engine::conjugate(rest.rotations[0]));
    CHECK(std::fabs(delta.x) < 1e-9);
    CHECK(std::fabs(delta.z) < 1e-9);
    for (int j = 1; j < hip; ++j)
      if (red.reduced_of[j] < 0) CHECK(std::fabs(engine::dot(full.rotation(f, j), sk.rest_rotation(j))) == doctest::Approx(1.0));
  }
}

TEST_CASE("expanding puts the travel on the file's root joint and keeps the joints below it at their offsets") {
  // The Truebones elephant: Hips (the file's root, which carries the travel in Truebones files) over
  // Bip01_Pelvis (the reduced root). A reduced motion that travels must come back with Hips moving and
  // the pelvis at its rest offset, and every kept joint where the reduced motion puts it.
  const PairedTarget paired = paired_with_dog("zoo/ganimator_Elephant_idle1.bvh");
  const ReducedSkeleton& red = paired.pairing.target.reduced;
  const engine::Skeleton& sk = paired.clip.skeleton;
  const int kept_root = red.original_of[0];
  REQUIRE(sk.parent(kept_root) >= 0);  // the case under test: a folded joint above the reduced root
  CHECK(body_joint(red, sk) == 0);      // Hips stands at the body, not on the ground
  const engine::Motion still = reduce_motion(red, sk, paired.clip.motion);
  engine::MotionDesc d;
  d.frame_time_s = still.frame_time_s();
  d.frame_count = still.frame_count();
  d.joint_count = red.skeleton.joint_count();
  for (int f = 0; f < d.frame_count; ++f)
    for (int j = 0; j < d.joint_count; ++j) {
      // Bones at their rest lengths, as a generator's output is (the file animates its translations).
      engine::Vec3 t = j == 0 ? still.translation(f, 0) + engine::Vec3{0.05 * f, 0, 0.02 * f}  // walk along x and z
                              : red.skeleton.rest_offset(j);
      d.local_translations.push_back(t);
      d.local_rotations.push_back(still.rotation(f, j));
    }
  auto travelling = engine::Motion::build(d, red.skeleton, "test");
  REQUIRE_MESSAGE(travelling, travelling.message());
  const engine::Motion full = expand_to_original(red, sk, *travelling);
  CHECK(worst_kept_joint_gap(red, *travelling, sk, full) < 1e-5 * paired.pairing.target.height);
  double worst_pelvis = 0;
  for (int f = 0; f < full.frame_count(); ++f)
    worst_pelvis = std::max(worst_pelvis, engine::length(full.translation(f, kept_root) - sk.rest_offset(kept_root)));
  CHECK(worst_pelvis < 1e-6 * paired.pairing.target.height);
  const engine::Vec3 moved = full.translation(full.frame_count() - 1, 0) - full.translation(0, 0);
  CHECK(moved[0] == doctest::Approx(0.05 * (full.frame_count() - 1)).epsilon(0.01));
}

TEST_CASE("training refuses a source clip of another skeleton, naming the file") {
  TrainerInputs in = test::tiny_inputs();
  in.source_clips.push_back(test::sample_clip("hamster_poses.bvh"));
  auto t = Trainer::create(in);
  REQUIRE_FALSE(t);
  CHECK(t.message().find("hamster_poses.bvh") != std::string::npos);
  CHECK(t.message().find("not the model's source skeleton") != std::string::npos);
}

TEST_CASE("training refuses an empty list of target pose files") {
  TrainerInputs in = test::tiny_inputs();
  in.target_poses.clear();
  auto t = Trainer::create(in);
  REQUIRE_FALSE(t);
  CHECK(t.message().find("no target pose files") != std::string::npos);
}

TEST_CASE("training refuses source clips too short for one window") {
  TrainerInputs in = test::tiny_inputs();
  in.train.window = 128;  // the gallop clip has 78 frames at 30 fps
  auto t = Trainer::create(in);
  REQUIRE_FALSE(t);
  CHECK(t.message().find("no source clip is long enough") != std::string::npos);
  CHECK(t.message().find("(78)") != std::string::npos);
}

TEST_CASE("a resume refuses inputs of other skeletons than the model's") {
  auto t = test::make_trainer(test::tiny_inputs());
  const std::string path = test::temp_path("trainer_resume_refuse.p2m");
  REQUIRE(t->save(path));
  TrainerInputs in = test::tiny_inputs();
  in.target_poses = {test::sample_clip("hamster_poses.bvh")};
  auto r = Trainer::resume(path, in);
  REQUIRE_FALSE(r);
  CHECK(r.message().find("not the model's target skeleton") != std::string::npos);
  std::remove(path.c_str());
}

TEST_CASE("evaluation reports bounded metrics for a clip") {
  const PoseSet poses = model_pose_set(trained().model());
  CHECK(poses.count == 40);  // every frame of trex_poses.bvh
  auto m = evaluate_clip(trained().model(), test::load_shared_clip("dog/D1_010_KAN01_002.bvh"), poses);
  REQUIRE_MESSAGE(m, m.message());
  CHECK(m->frames == 78);
  CHECK(m->jitter >= 0);
  CHECK(m->contact_consistency >= 0);
  CHECK(m->contact_consistency <= 1);
  CHECK(m->precision >= 0);
  CHECK(m->recall <= 1);
  CHECK(m->precision_curve.size() == m->epsilons.size());
  // Precision grows with the threshold.
  for (size_t i = 1; i < m->precision_curve.size(); ++i) CHECK(m->precision_curve[i] >= m->precision_curve[i - 1]);
}

TEST_CASE("eval's numbers are those of the BVH that retarget writes, read back") {
  Trainer& t = trained();
  const PoseSet poses = model_pose_set(t.model());
  const engine::Clip source = test::load_shared_clip("dog/D1_053_KAN01_002.bvh");
  auto direct = evaluate_clip(t.model(), source, poses);
  REQUIRE_MESSAGE(direct, direct.message());
  auto written = t.retarget(source);
  REQUIRE(written);
  const std::string path = test::temp_path("eval_roundtrip.bvh");
  REQUIRE(engine::save_clip(path, *written));
  auto back = engine::load_clip(path);
  REQUIRE_MESSAGE(back, back.message());
  std::remove(path.c_str());
  auto read = evaluate_written(t.model(), source, *back, poses);
  REQUIRE_MESSAGE(read, read.message());
  // The BVH keeps about six significant digits: the metrics agree to well below their own scale.
  CHECK(read->frames == direct->frames);
  CHECK(read->jitter == doctest::Approx(direct->jitter).epsilon(1e-3));
  CHECK(read->contact_height == doctest::Approx(direct->contact_height).epsilon(1e-3));
  CHECK(read->penetration == doctest::Approx(direct->penetration).epsilon(1e-3));
  CHECK(read->foot_slide == doctest::Approx(direct->foot_slide).epsilon(1e-3));
  CHECK(read->contact_consistency == doctest::Approx(direct->contact_consistency).epsilon(0.01));
  CHECK(read->source_contact == direct->source_contact);
  CHECK(read->precision == doctest::Approx(direct->precision).epsilon(0.02));
  // This walk has the dog's feet on the ground most of the time (a clip that can fail the contact metrics).
  CHECK(direct->source_contact > 0.4);
}

TEST_CASE("evaluation refuses a written clip whose length is not its source's") {
  Trainer& t = trained();
  const engine::Clip source = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  auto written = t.retarget(source);
  REQUIRE(written);
  auto m = evaluate_written(t.model(), first_frames(source, 100), *written, model_pose_set(t.model()));
  REQUIRE_FALSE(m);
  CHECK(m.message().find("does not match its source's length") != std::string::npos);
}

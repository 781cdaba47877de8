// The steps of Model::retarget one by one (by hand where they are arithmetic, against the pipeline where
// they compose), and the Model apart from the Trainer: loaded from the file, it retargets the same clip.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/analysis.h"
#include "engine/kinematics.h"
#include "retarget/dataset.h"
#include "retarget/metrics.h"
#include "retarget/model.h"
#include "retarget/nn/autograd.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

Trainer& trained() { return test::trained_tiny(); }

ClipFeatures counting(int slots, int frames) {
  ClipFeatures f;
  f.slots = slots;
  f.frames = frames;
  for (int t = 0; t < frames; ++t)
    for (int c = 0; c < slots * 6; ++c) f.data.push_back(static_cast<float>(100 * t + c));
  return f;
}

double lowest_planted_median(const ModelFile& m, const engine::Motion& motion, const std::vector<unsigned char>& labels) {
  const PositionTrack tr = world_track(m.pairing.target.reduced.skeleton, motion);
  const int up = engine::up_index(m.pairing.target.up);
  const size_t k = m.pairing.target.feet.size();
  std::vector<double> h;
  for (int f = 0; f < tr.frames; ++f)
    for (size_t i = 0; i < k; ++i)
      if (labels[f * k + i]) h.push_back(tr.at(f, m.pairing.target.feet[i])[up]);
  std::sort(h.begin(), h.end());
  return h[h.size() / 2];
}

}  // namespace

TEST_CASE("to network layout: channel-major, padded with the last frame to a multiple of the strides") {
  const ClipFeatures f = counting(2, 5);
  const nn::Tensor x = to_network_layout(f, 4, 6);
  REQUIRE(x.dim(0) == 1);
  REQUIRE(x.dim(1) == 12);
  REQUIRE(x.dim(2) == 8);  // at least 6 frames, rounded up to a multiple of 4
  CHECK(x.data()[3 * 8 + 2] == 203.0f);  // channel 3, frame 2
  CHECK(x.data()[3 * 8 + 7] == 403.0f);  // padding repeats frame 4
  CHECK(to_network_layout(f, 1, 1).dim(2) == 5);
}

TEST_CASE("from network layout crops to the clip and denormalizes per channel") {
  nn::Tensor y = nn::Tensor::zeros(nn::Shape{1, 12, 8});
  y.data()[5 * 8 + 1] = 2.0f;  // channel 5, frame 1
  NormStats s;
  s.mean.assign(12, 1.0f);
  s.std.assign(12, 3.0f);
  const ClipFeatures f = from_network_layout(y, 3, 30.0, s);
  CHECK(f.frames == 3);
  CHECK(f.slots == 2);
  CHECK(f.at(1, 0, 5) == 7.0f);  // 2 * 3 + 1
  CHECK(f.at(2, 1, 0) == 1.0f);
}

TEST_CASE("G runs without a graph and gives the generator's forward") {
  const Model& m = trained().model();
  const int c = static_cast<int>(m.spec().source_stats.mean.size());
  nn::Tensor x = nn::Tensor::zeros(nn::Shape{1, c, 16});
  for (int64_t i = 0; i < x.numel(); ++i) x.data()[i] = 0.01f * static_cast<float>(i % 17);
  const nn::Tensor y = run_generator(*m.networks().g, x, 1);
  CHECK_FALSE(y.requires_grad());
  nn::Tensor want;
  {
    nn::NoGradGuard g;
    want = m.networks().g->forward(x);
  }
  REQUIRE(y.numel() == want.numel());
  for (int64_t i = 0; i < y.numel(); ++i) CHECK(y.data()[i] == want.data()[i]);
}

TEST_CASE("constraints: constant joints take their value; the root is the source's (velocity scaled) unless the network's is asked") {
  ModelFile m = trained().model().spec();
  const int slots = m.pairing.target.reduced.skeleton.joint_count() + 1;
  const int src_slots = m.pairing.source.reduced.skeleton.joint_count() + 1;
  ClipFeatures out = counting(slots, 3), raw = counting(src_slots, 3);
  REQUIRE_FALSE(m.target_constant.joints.empty());
  const int j = m.target_constant.joints.front();
  for (float& v : out.data) v += 0.5f;  // the network's numbers differ from the source's everywhere
  const ClipFeatures network = out;
  apply_constraints(m, raw, &out, RootFrom::kNetwork);
  for (int t = 0; t < 3; ++t)
    for (int c = 0; c < 6; ++c) CHECK(out.at(t, j, c) == m.target_constant.values.front()[c]);
  CHECK(out.at(1, 0, 2) == network.at(1, 0, 2));  // p2m asked for its own root: the network's
  CHECK(out.at(2, slots - 1, 0) == network.at(2, slots - 1, 0));
  const double ratio = m.pairing.target_over_source_h();
  const int up = engine::up_index(kReducedUp);
  REQUIRE(m.model.grounded_root);
  // p2m with the root from the source (the default): orientation and travel copied, the height its own.
  out = network;
  apply_constraints(m, raw, &out);
  CHECK(out.at(1, 0, 2) == raw.at(1, 0, 2));
  CHECK(out.at(2, slots - 1, 0) == doctest::Approx(raw.at(2, src_slots - 1, 0) * ratio));
  CHECK(out.at(2, slots - 1, 2) == doctest::Approx(raw.at(2, src_slots - 1, 2) * ratio));
  CHECK(out.at(2, slots - 1, up) == network.at(2, slots - 1, up));
  // Frame-level: the source's root whatever is asked, its height scaled too.
  out = network;
  m.model.variant = Variant::kFrameLevel;
  apply_constraints(m, raw, &out, RootFrom::kNetwork);
  CHECK(out.at(1, 0, 2) == raw.at(1, 0, 2));
  CHECK(out.at(2, slots - 1, 0) == doctest::Approx(raw.at(2, src_slots - 1, 0) * ratio));
  CHECK(out.at(2, slots - 1, up) == doctest::Approx(raw.at(2, src_slots - 1, up) * ratio));
}

TEST_CASE("features to motion: the path starts at the source's scaled start, the height is the ground's plus the channel") {
  const ModelFile& m = trained().model().spec();
  REQUIRE(m.model.grounded_root);
  const RetargetDetail d = *trained().model().retarget_detailed(test::load_shared_clip("dog/D1_010_KAN01_002.bvh"),
                                                                 RetargetOptions{false});
  const int slots = m.pairing.target.reduced.skeleton.joint_count() + 1;
  ClipFeatures f = counting(slots, 4);
  for (float& v : f.data) v = 0.0f;
  for (int t = 0; t < 4; ++t) {
    for (int s = 0; s + 1 < slots; ++s) {  // identity rotations
      f.data[t * slots * 6 + s * 6 + 0] = 1.0f;
      f.data[t * slots * 6 + s * 6 + 4] = 1.0f;
    }
    f.data[t * slots * 6 + (slots - 1) * 6 + 0] = 2.0f;  // 2 per frame along x
  }
  const int up = engine::up_index(m.pairing.target.up);
  f.data[2 * slots * 6 + (slots - 1) * 6 + up] = 5.0f;  // frame 2 stands 5 above the ground
  auto motion = target_motion(m, f, d.source_reduced);
  REQUIRE(motion);
  const engine::Vec3 start = d.source_reduced.root_translation(0) * m.pairing.target_over_source_h();
  CHECK(motion->root_translation(3)[0] == doctest::Approx(start[0] + 6.0));  // x is horizontal (Y or Z up)
  CHECK(motion->root_translation(2)[up] == doctest::Approx(m.target_ground + 5.0));
  CHECK(motion->root_translation(1)[up] == doctest::Approx(m.target_ground));
}

TEST_CASE("grounding moves the whole clip by one offset that puts the planted feet's median on the ground") {
  const Model& model = trained().model();
  const ModelFile& m = model.spec();
  const RetargetDetail d = *model.retarget_detailed(test::load_shared_clip("dog/D1_053_KAN01_002.bvh"), RetargetOptions{false});
  const auto labels = engine::foot_contacts(m.pairing.source.reduced.skeleton, d.source_reduced, m.pairing.source.feet,
                                            m.pairing.source.height, m.train.contact_epsilon, m.train.fps);
  const engine::Motion g = ground_clip(m, d.target_reduced, labels);
  CHECK(lowest_planted_median(m, g, labels) == doctest::Approx(m.target_ground).epsilon(1e-6).scale(m.pairing.target.height));
  // One offset: every frame's root moved by the same amount, nothing else touched.
  const int up = engine::up_index(m.pairing.target.up);
  const double offset = g.root_translation(0)[up] - d.target_reduced.root_translation(0)[up];
  for (int f = 0; f < g.frame_count(); ++f) {
    CHECK(g.root_translation(f)[up] - d.target_reduced.root_translation(f)[up] == doctest::Approx(offset));
    CHECK(g.rotation(f, 3).w == doctest::Approx(d.target_reduced.rotation(f, 3).w).scale(1.0).epsilon(1e-12));  // build renormalizes
  }
  // Every foot standing 0.05 H higher when planted (its sole): the same clip, 0.05 H higher.
  const double sole = 0.05 * m.pairing.target.height;
  const engine::Motion raised = ground_clip(m, d.target_reduced, labels, std::vector<double>(m.pairing.target.feet.size(), sole));
  CHECK(raised.root_translation(0)[up] - g.root_translation(0)[up] == doctest::Approx(sole));
  // No contact at all: nothing to ground on, the clip is kept.
  const engine::Motion same = ground_clip(m, d.target_reduced, std::vector<unsigned char>(labels.size(), 0));
  CHECK(same.root_translation(5)[up] == d.target_reduced.root_translation(5)[up]);
}

TEST_CASE("expand to the file's skeleton writes the target's own joints and names the clip after its source") {
  const Model& model = trained().model();
  const engine::Clip dog = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  const RetargetDetail d = *model.retarget_detailed(dog);
  const engine::Clip c = expand_to_file(model.spec(), d.target_reduced, dog);
  CHECK(c.skeleton.names() == model.target_skeleton().names());
  CHECK(c.source == dog.source);
  CHECK(c.motion.frame_count() == d.target_reduced.frame_count());
}

TEST_CASE("Model::retarget is its steps composed, and cleanup off is the network's output alone") {
  const Model& model = trained().model();
  const ModelFile& m = model.spec();
  const engine::Clip dog = test::load_shared_clip("dog/D1_053_KAN01_002.bvh");
  const RetargetDetail raw = *model.retarget_detailed(dog, RetargetOptions{false});
  const ClipFeatures src = motion_features(m.pairing.source.reduced.skeleton, raw.source_reduced, m.train.fps, true,
                                           source_anchor(m));
  ClipFeatures x = src;
  normalize(m.source_stats, &x);
  const nn::Tensor y = run_generator(*model.networks().g, to_network_layout(x, 4, m.train.window), 1);
  ClipFeatures out = from_network_layout(y, x.frames, m.train.fps, m.target_stats);
  apply_constraints(m, src, &out);
  const engine::Motion by_steps = *target_motion(m, out, raw.source_reduced);
  for (int f = 0; f < by_steps.frame_count(); f += 7)
    CHECK(engine::length(by_steps.root_translation(f) - raw.target_reduced.root_translation(f)) < 1e-6);
  // Cleanup on: grounding then the foot lock; the planted feet end up on the ground.
  const RetargetDetail cleaned = *model.retarget_detailed(dog);
  const auto labels = engine::foot_contacts(m.pairing.source.reduced.skeleton, cleaned.source_reduced, m.pairing.source.feet,
                                            m.pairing.source.height, m.train.contact_epsilon, m.train.fps);
  CHECK(std::fabs(lowest_planted_median(m, cleaned.target_reduced, labels) - m.target_ground) <
        0.01 * m.pairing.target.height);
}

TEST_CASE("a Model loaded from the file retargets exactly as the Trainer that saved it") {
  const std::string path = test::temp_path("model_steps.p2m");
  REQUIRE(trained().save(path));
  auto loaded = Model::load(path);
  std::remove(path.c_str());
  REQUIRE_MESSAGE(loaded, loaded.message());
  const engine::Clip dog = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  auto a = loaded->retarget(dog);
  auto b = trained().retarget(dog);
  REQUIRE(a);
  REQUIRE(b);
  for (int f = 0; f < a->motion.frame_count(); f += 5)
    for (int j = 0; j < a->motion.joint_count(); ++j) {
      CHECK(engine::length(a->motion.translation(f, j) - b->motion.translation(f, j)) == 0.0);
      CHECK(a->motion.rotation(f, j).w == b->motion.rotation(f, j).w);
    }
}

TEST_CASE("a single pose is retargeted as that pose held for a training window, and comes back as one frame") {
  // pan_dog_std.bvh states 60 fps; the hold is at the model's rate whatever a one-frame file says.
  const Model& model = trained().model();
  const ModelFile& m = model.spec();
  const engine::Clip pose = test::load_shared_clip("dog/pan_dog_std.bvh");  // the MANN dog's one reference frame
  REQUIRE(pose.motion.frame_count() == 1);
  // The same pose held still for one training window at the model's rate, built here frame by frame.
  const int frames = m.train.window;
  engine::MotionDesc d = pose.motion.desc();
  d.frame_time_s = 1.0 / m.train.fps;
  d.frame_count = frames;
  d.local_translations.clear();
  d.local_rotations.clear();
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < pose.motion.joint_count(); ++j) {
      d.local_translations.push_back(pose.motion.translation(0, j));
      d.local_rotations.push_back(pose.motion.rotation(0, j));
    }
  engine::Clip held = pose;
  held.motion = *engine::Motion::build(d, pose.skeleton);
  for (bool cleanup : {false, true}) {
    INFO("cleanup " << cleanup);
    auto one = model.retarget_detailed(pose, RetargetOptions{cleanup});
    auto many = model.retarget_detailed(held, RetargetOptions{cleanup});
    REQUIRE_MESSAGE(one, one.message());
    REQUIRE_MESSAGE(many, many.message());
    REQUIRE(one->clip.motion.frame_count() == 1);
    REQUIRE(one->source_reduced.frame_count() == 1);
    REQUIRE(one->target_reduced.frame_count() == 1);
    REQUIRE(one->clip.skeleton.joint_count() == m.target_skeleton.joint_count());
    for (int j = 0; j < one->clip.motion.joint_count(); ++j) {
      CHECK(engine::length(one->clip.motion.translation(0, j) - many->clip.motion.translation(0, j)) == 0.0);
      const engine::Quat a = one->clip.motion.rotation(0, j), b = many->clip.motion.rotation(0, j);
      CHECK(a.w == b.w);
      CHECK(a.x == b.x);
      CHECK(a.y == b.y);
      CHECK(a.z == b.z);
    }
  }
}

TEST_CASE("a clip whose frame time would make it longer than kMaxFrames at the model's rate is refused, not resampled") {
  const Model& model = trained().model();
  engine::Clip slow = test::load_shared_clip("dog/D1_053_KAN01_002.bvh");
  engine::MotionDesc d = slow.motion.desc();
  d.frame_time_s = 100.0;  // 3844 frames of 100 s: 11.5 million frames at 30 fps
  slow.motion = *engine::Motion::build(d, slow.skeleton);
  auto out = model.retarget_detailed(slow);
  REQUIRE_FALSE(out);
  CHECK(out.message().find("clip too long once resampled") != std::string::npos);
  CHECK(out.message().find("D1_053_KAN01_002") != std::string::npos);
  // At 2 s a frame it is 230 k frames: within the bound.
  d.frame_time_s = 2.0;
  slow.motion = *engine::Motion::build(d, slow.skeleton);
  CHECK(check_resampled_length(slow, model.spec().train.fps));
}

// The README's demo, shortened: the samples' dog gaits onto the T.rex pose set, a dog walk retargeted and
// written as BVH, read back and judged: the tail lies within the angles the T.rex's own poses give it
// (it pointed straight up when the dog's root frame was copied onto the T.rex), and the written clip's
// grounding metrics hold with the cleanup on.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/analysis.h"
#include "engine/clip_io.h"
#include "engine/kinematics.h"
#include "retarget/evaluation.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

// Per frame, the elevation (degrees above the ground plane) of the tail: from its chain's first joint to
// its end-effector, on the file's skeleton.
std::vector<double> tail_elevations(const Pairing& p, const engine::Skeleton& sk, const engine::Motion& m) {
  int top = -1, tip = -1;
  for (const RoleChain& c : p.target.chains)
    if (c.role == Role::kTail && !c.joints.empty()) {
      top = p.target.reduced.original_of[c.joints.front()];
      tip = p.target.reduced.original_of[c.joints.back()];
    }
  REQUIRE(top >= 0);
  const int up = engine::up_index(p.target.up);
  std::vector<double> out;
  for (int f = 0; f < m.frame_count(); ++f) {
    const engine::WorldPose w = engine::world_pose(sk, m, f);
    engine::Vec3 v = w.positions[tip] - w.positions[top];
    const double rise = v[up];
    v[up] = 0;
    out.push_back(std::atan2(rise, engine::length(v)) * 180.0 / engine::kPi);
  }
  return out;
}

}  // namespace

TEST_CASE("the samples' T.rex demo: tail within its pose set's range, planted feet on the ground, on the written BVH") {
  TrainerInputs in;
  in.source_clips.push_back(test::sample_clip("dog_gaits.bvh"));
  in.target_poses.push_back(test::sample_clip("trex_poses.bvh"));
  in.train.batch_size = 4;
  in.train.window = 32;
  in.train.threads = 1;
  auto trainer = test::make_trainer(std::move(in));
  for (int i = 0; i < 5; ++i) REQUIRE(trainer->step());
  const Model& model = trainer->model();
  const engine::Clip walk = test::sample_clip("dog_walk_short.bvh");
  auto written = model.retarget(walk);
  REQUIRE_MESSAGE(written, written.message());
  const std::string path = test::temp_path("trex_demo.bvh");
  REQUIRE(engine::save_clip(path, *written));
  auto back = engine::load_clip(path);
  std::remove(path.c_str());
  REQUIRE_MESSAGE(back, back.message());

  const engine::Clip poses = test::sample_clip("trex_poses.bvh");
  const std::vector<double> pose_tail = tail_elevations(model.pairing(), poses.skeleton, poses.motion);
  const auto [lo, hi] = std::minmax_element(pose_tail.begin(), pose_tail.end());
  std::vector<double> tail = tail_elevations(model.pairing(), back->skeleton, back->motion);
  std::sort(tail.begin(), tail.end());
  const double median = tail[tail.size() / 2];
  CHECK_MESSAGE(median >= *lo - 15.0, "tail " << median << " deg, poses " << *lo << ".." << *hi);
  CHECK_MESSAGE(median <= *hi + 15.0, "tail " << median << " deg, poses " << *lo << ".." << *hi);

  auto m = evaluate_written(model, walk, *back, model_pose_set(model));
  REQUIRE_MESSAGE(m, m.message());
  CHECK(m->source_contact > 0.2);  // the dog walks: its feet are planted a good part of the time
  CHECK(m->penetration <= 0.05);
  CHECK(m->contact_height <= 0.05);
  // The network's own output (no cleanup) already stands on the ground.
  auto raw = evaluate_clip(model, walk, model_pose_set(model), kDefaultPoseEpsilon, RetargetOptions{false});
  REQUIRE_MESSAGE(raw, raw.message());
  CHECK(raw->penetration <= 0.05);
  CHECK(raw->contact_height <= 0.06);
}

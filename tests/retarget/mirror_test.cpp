// Left/right mirroring of the source's clips (mirror.h): on real files, the mirrored clip is the
// original reflected across X = 0 with each left limb in its right partner's place, checked by
// forward kinematics of both; and its foot contacts are the original's with left and right swapped.
#include <doctest/doctest.h>

#include <cmath>

#include "clip_loading.h"
#include "engine/analysis.h"
#include "engine/kinematics.h"
#include "retarget/dataset.h"
#include "retarget/mirror.h"
#include "retarget/pairing.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

struct DogSide {
  engine::Clip dog;
  Pairing pairing;
};

DogSide dog_and_fox(const std::string& clip) {
  DogSide d{test::load_shared_clip(clip), {}};
  const engine::Clip fox = test::load_shared_clip("gltf/Fox.glb");
  auto p = pair_skeletons(d.dog.skeleton, d.dog.motion, fox.skeleton, fox.motion);
  REQUIRE_MESSAGE(p, p.message());
  d.pairing = std::move(*p);
  return d;
}

// A dog clip on its reduced skeleton, the side's mirror map and the clip's mirror image.
struct MirroredClip {
  DogSide dog;
  MirrorMap map;
  engine::Motion motion, mirrored;
  const SidePairing& side() const { return dog.pairing.source; }
  const engine::Skeleton& skeleton() const { return side().reduced.skeleton; }
};

MirroredClip mirrored_clip(const std::string& clip) {
  MirroredClip c{dog_and_fox(clip), {}, {}, {}};
  const auto map = mirror_map(c.side());
  REQUIRE(map);
  c.map = *map;
  c.motion = reduce_and_resample(c.side().reduced, c.dog.dog.skeleton, c.dog.dog.motion, 0);
  c.mirrored = mirror_motion(c.skeleton(), c.map, c.motion);
  return c;
}

}  // namespace

TEST_CASE("a mirrored dog clip is the clip reflected across X = 0 with left and right limbs swapped") {
  const MirroredClip c = mirrored_clip("dog/D1_053_KAN01_002.bvh");
  const SidePairing& side = c.side();
  const engine::Skeleton& sk = c.skeleton();
  const MirrorMap* map = &c.map;
  int swapped = 0;
  for (int j = 0; j < sk.joint_count(); ++j) {
    CHECK(map->partner[map->partner[j]] == j);
    swapped += map->partner[j] != j;
  }
  CHECK(swapped >= 8);  // four legs of at least two joints each

  const engine::Motion& m = c.motion;
  const engine::Motion& mirrored = c.mirrored;
  REQUIRE(mirrored.frame_count() == m.frame_count());
  double worst = 0;
  for (int f = 0; f < m.frame_count(); f += 7) {
    const engine::WorldPose a = engine::world_pose(sk, m, f);
    const engine::WorldPose b = engine::world_pose(sk, mirrored, f);
    for (int j = 0; j < sk.joint_count(); ++j) {
      const engine::Vec3 p = a.positions[j];
      worst = std::max(worst, engine::length(b.positions[map->partner[j]] - engine::Vec3{-p.x, p.y, p.z}));
    }
  }
  // Exact up to the rest offsets' asymmetry, which mirror_map bounds by kMirrorTolerance * H per bone.
  CHECK(worst < 0.02 * side.height);

  // Mirroring twice gives the clip back.
  const engine::Motion twice = mirror_motion(sk, *map, mirrored);
  for (int f = 0; f < m.frame_count(); f += 11)
    for (int j = 0; j < sk.joint_count(); ++j) {
      CHECK(std::fabs(engine::dot(twice.rotation(f, j), m.rotation(f, j))) == doctest::Approx(1.0).epsilon(1e-9));
      CHECK(engine::length(twice.translation(f, j) - m.translation(f, j)) < 1e-9 * side.height);
    }
}

TEST_CASE("the mirrored clip's feet touch the ground when the partner feet of the original do") {
  const MirroredClip c = mirrored_clip("dog/D1_ex03_KAN02_012.bvh");
  const SidePairing& side = c.side();
  std::vector<int> partner_feet;
  for (int foot : side.feet) partner_feet.push_back(c.map.partner[foot]);
  const std::vector<unsigned char> original = engine::foot_contacts(c.skeleton(), c.motion, side.feet, side.height);
  const std::vector<unsigned char> swapped = engine::foot_contacts(c.skeleton(), c.mirrored, partner_feet, side.height);
  REQUIRE(original.size() == swapped.size());
  int same = 0, contacts = 0;
  for (size_t i = 0; i < original.size(); ++i) {
    same += original[i] == swapped[i];
    contacts += original[i];
  }
  CHECK(contacts > static_cast<int>(original.size()) / 4);  // a walk: the labels can disagree
  CHECK(same >= static_cast<int>(original.size()) - 2);
}

TEST_CASE("a skeleton whose left and right legs differ has no mirror") {
  const DogSide d = dog_and_fox("dog/D1_053_KAN01_002.bvh");
  SidePairing side = d.pairing.source;
  int left_foot = -1;
  for (const RoleChain& c : side.chains)
    if (c.role == Role::kHindLeft) left_foot = c.joints.back();
  REQUIRE(left_foot > 0);
  engine::SkeletonDesc desc = side.reduced.skeleton.desc();
  desc.rest_offsets[left_foot] = desc.rest_offsets[left_foot] * 1.5;
  auto sk = engine::Skeleton::build(std::move(desc));
  REQUIRE(sk);
  side.reduced.skeleton = *sk;
  CHECK_FALSE(mirror_map(side));
}

// The pairing matrix on the real data: every dog clip alone and all together, against every
// biped and quadruped target, pairs with no options; the crab and a skeleton that never branches
// are refused, naming their file and listing their chains. Pairing only, no training.
#include <doctest/doctest.h>

#include <algorithm>
#include <map>

#include "engine/clip_io.h"
#include "retarget/pairing.h"
#include "tests/test_paths.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

const char* const kDogClips[] = {"D1_004_KAN01_001", "D1_007_KAN01_001", "D1_008_KAN01_001",
                                 "D1_009_KAN01_002", "D1_010_KAN01_002", "D1_010_KAN01_004",
                                 "D1_053_KAN01_002", "D1_ex03_KAN02_012", "pan_dog_std"};

struct Target {
  const char* rel;
  size_t feet;  // quadrupeds stand on four
  int slots;    // 9 with a tail on both sides, 8 without
};
const Target kTargets[] = {
    {"gltf/Fox.glb", 4, 9},
    {"gltf/BrainStem.glb", 2, 8},
    {"gltf/CesiumMan.glb", 2, 8},
    {"zoo/ganimator_Elephant_idle1.bvh", 4, 9},
    {"zoo/truebones_Chicken_Walk.bvh", 2, 9},
    {"zoo/truebones_Chicken_IdlePecking.bvh", 2, 9},
    {"zoo/truebones_Chicken_TPOSE.bvh", 2, 9},
    {"human/cmu_01_01.bvh", 2, 8},
    {"human/lafan1_dance1_subject1.bvh", 2, 8},
    {"human/lafan1_push1_subject2.bvh", 2, 8},
    {"human/lafan1_walk4_subject1.bvh", 2, 8},
    {"human/mixamo_Joe_Walk-In-Circle.bvh", 2, 8},
    {"human/mixamo_Malcolm_Gangnam-Style.bvh", 2, 8},
    {"human/pan_hum_std.bvh", 2, 8},
    {"human/xia_normal.bvh", 2, 8},
};

// Every file is read once per test run: as `p2m train` reads them (pose sources for targets).
const std::vector<engine::Clip>& files(const std::string& path) {
  static std::map<std::string, std::vector<engine::Clip>> cache;
  auto it = cache.find(path);
  if (it == cache.end()) {
    auto loaded = engine::load_pose_sources(path);
    REQUIRE_MESSAGE(loaded, loaded.message());
    it = cache.emplace(path, std::move(*loaded)).first;
  }
  return it->second;
}

std::string dog(const std::string& name) { return test::shared_data("dog/" + name + ".bvh"); }

std::vector<std::vector<engine::Clip>> source_sets() {
  std::vector<std::vector<engine::Clip>> sets;
  std::vector<engine::Clip> all;
  for (const char* name : kDogClips) {
    sets.push_back(files(dog(name)));
    all.push_back(files(dog(name)).front());
  }
  sets.push_back(all);
  return sets;
}

std::string label(const std::vector<engine::Clip>& set) {
  return set.size() == 1 ? set.front().source : "all " + std::to_string(set.size()) + " dog clips";
}

}  // namespace

TEST_CASE("every dog source set pairs with every biped and quadruped target, with no options") {
  for (const auto& source : source_sets()) {
    for (const Target& t : kTargets) {
      const auto& target = files(test::shared_data(t.rel));
      auto p = pair_skeletons(source, target);
      INFO(label(source), " x ", t.rel);
      REQUIRE_MESSAGE(p, p.message());
      CHECK(p->foot_roles.size() == t.feet);
      CHECK(p->final_slots == t.slots);
      CHECK(p->source.feet.size() == t.feet);
      CHECK(p->target.feet.size() == t.feet);
      CHECK(p->source_level_slots.back() == p->target_level_slots.back());
    }
  }
}

TEST_CASE("the crab is refused for every source set, naming the crab's file and listing its chains") {
  const std::string crab = test::shared_data("zoo/ganimator_Crab-dance-long.bvh");
  for (const auto& source : source_sets()) {
    INFO(label(source));
    auto p = pair_skeletons(source, files(crab));
    REQUIRE_FALSE(p);
    const std::string& m = p.message();
    // The message starts with the crab's file (the one at fault), never a source clip.
    CHECK(m.rfind(crab + ": no pairing: the chains differ; expected 2 (biped) or 4 (quadruped) legs, one pair "
                         "from each joint, found 8 (",
                  0) == 0);
    for (const char* chain : {"DEF_BN_Leg_L_11..DEF_BN_Leg_L_15_end_End", "DEF_BN_leg_R_06..DEF_BN_Leg_R_10_end_End",
                              "DEF_BN_Arm_L_01..DEF_BN_Arm_L_03_end_End", "DEF_BN_Eye_R_01..DEF_BN_Eye_R_03_end_End"})
      CHECK_MESSAGE(m.find(chain) != std::string::npos, chain);
  }
  // As the source, the crab is still the file named.
  auto p = pair_skeletons(files(crab), files(dog("D1_010_KAN01_002")));
  REQUIRE_FALSE(p);
  CHECK(p.message().rfind(crab + ": no pairing", 0) == 0);
}

TEST_CASE("a skeleton that never branches is refused, naming its file and its one chain") {
  const std::string chain = test::fixture("bvh/single_chain.bvh");
  for (const auto& source : source_sets()) {
    INFO(label(source));
    auto p = pair_skeletons(source, files(chain));
    REQUIRE_FALSE(p);
    CHECK(p.message().rfind(chain + ": no pairing: the skeleton never branches; expected a body with limbs, found a "
                                    "single chain of 4 joints (Hips..Neck_End)",
                            0) == 0);
  }
}

TEST_CASE("inspect's analysis and the pairing name the same feet on every real file") {
  std::vector<std::string> all = {test::shared_data("zoo/ganimator_Crab-dance-long.bvh")};
  for (const char* name : kDogClips) all.push_back(dog(name));
  for (const Target& t : kTargets) all.push_back(test::shared_data(t.rel));
  const auto& quadruped = files(dog("D1_010_KAN01_002"));
  for (const std::string& path : all) {
    INFO(path);
    const engine::Clip& c = files(path).front();
    // What `p2m inspect` prints: the analysis of the file's (first) clip.
    const engine::SkeletonAnalysis a = engine::analyze_skeleton(c.skeleton, c.motion, path);
    std::vector<std::string> inspect_feet;
    for (int f : a.feet) inspect_feet.push_back(c.skeleton.name(f));
    auto p = pair_skeletons(quadruped, {c});
    if (!a.has_roles()) {  // the crab: no pairing, and the analysis says the same
      CHECK_FALSE(p);
      CHECK(p.message() == a.roles.message() + " (" + quadruped.front().source +
                               " has head, front-left, front-right, hind-left, hind-right, tail)");
      continue;
    }
    REQUIRE_MESSAGE(p, p.message());
    std::vector<std::string> pairing_feet;
    for (int f : p->target.feet) pairing_feet.push_back(p->target.reduced.skeleton.name(f));
    CHECK(pairing_feet == inspect_feet);
    CHECK(p->target.height == doctest::Approx(a.height).epsilon(1e-12));
  }
}

TEST_CASE("the side analysis is judged over all files: one clip's answer holds for the set") {
  // Every dog clip alone finds the same four paws in the same role order as all together.
  std::vector<engine::SideFile> together;
  for (const char* name : kDogClips) {
    const engine::Clip& c = files(dog(name)).front();
    together.push_back({&c.skeleton, &c.motion, c.source});
  }
  auto all = engine::analyze_side(together);
  REQUIRE(all);
  REQUIRE(all->has_roles());
  const engine::Skeleton& sk = *together.front().skeleton;
  std::vector<std::string> feet;
  for (int f : all->feet) feet.push_back(sk.name(f));
  CHECK(feet == std::vector<std::string>{"LeftFoot_End", "RightFoot_End", "LeftHand_End", "RightHand_End"});
  CHECK(all->limbs.at(engine::Role::kTail).front() == sk.find("Tail"));
  CHECK(all->limbs.at(engine::Role::kHead).back() == sk.find("Head_End"));
  CHECK(all->file.find("and 8 more files") != std::string::npos);
  for (const engine::SideFile& f : together) {
    auto one = engine::analyze_side({f});
    REQUIRE(one);
    INFO(f.file);
    CHECK(one->feet == all->feet);
    CHECK(one->limbs == all->limbs);
    CHECK(one->up == engine::UpAxis::Y);
    CHECK(one->height == doctest::Approx(all->height));
  }
  // Files of another skeleton in one side are refused, naming the file.
  const engine::Clip& fox = files(test::shared_data("gltf/Fox.glb")).front();
  together.push_back({&fox.skeleton, &fox.motion, fox.source});
  auto mixed = engine::analyze_side(together);
  REQUIRE_FALSE(mixed);
  CHECK(mixed.message().rfind(fox.source + ": not the skeleton of", 0) == 0);
}

// Topology plans against docs/method.md §3's worked numbers and hand-derived neighbour sets.
#include <doctest/doctest.h>

#include <algorithm>

#include "retarget/topology.h"
#include "tests/reference_skeletons.h"

using namespace p2m::retarget;

namespace {

using p2m::test::kDogParents;
using p2m::test::kTrexParents;
// The real MANN dog file's order (the shoulders hang from Spine1, joint 2) + velocity node.
const std::vector<int> kDogFileParents = {-1, 0, 1, 2,  3,  4,  2,  6,  7,  8,  9,  2,  11, 12,
                                          13, 14, 0, 16, 17, 18, 0, 20, 21, 22, 0, 24, 25, 0};

TopologyPlan plan(const std::vector<int>& parents, TopologyOptions o = {}) {
  auto r = plan_topology(parents, o);
  REQUIRE_MESSAGE(r, r.message());
  return *r;
}

bool has(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

TEST_CASE("the dog pools 28 -> 17 -> 9 slots as docs/method.md §3 works out") {
  const TopologyPlan p = plan(kDogParents);
  REQUIRE(p.layers.size() == 2);
  CHECK(p.layers[0].in_slots == 28);
  CHECK(p.layers[0].out_slots == 17);
  CHECK(p.layers[1].in_slots == 17);
  CHECK(p.layers[1].out_slots == 9);
  CHECK(p.final_slots == 9);
}

TEST_CASE("the real dog file's joint order pools to the same 28 -> 17 -> 9") {
  const TopologyPlan p = plan(kDogFileParents);
  CHECK(p.layers[0].in_slots == 28);
  CHECK(p.layers[0].out_slots == 17);
  CHECK(p.final_slots == 9);
}

TEST_CASE("mask density is about 25 percent at layer 0 and 50 percent at layer 1 for the dog") {
  // With the released global neighbourhood the reference gives 198/784 and 143/289.
  TopologyOptions released;
  released.global = GlobalNeighbourhood::kReleased;
  const TopologyPlan r = plan(kDogParents, released);
  CHECK(mask_density(r.layers[0]) == doctest::Approx(198.0 / 784.0));
  CHECK(mask_density(r.layers[1]) == doctest::Approx(143.0 / 289.0));
  const TopologyPlan f = plan(kDogParents);
  CHECK(mask_density(f.layers[0]) == doctest::Approx(0.25).epsilon(0.1));
  CHECK(mask_density(f.layers[1]) == doctest::Approx(0.5).epsilon(0.1));
}

TEST_CASE("dog and T.rex pool to the same number of final slots") {
  const TopologyPlan dog = plan(kDogParents);
  const TopologyPlan trex = plan(kTrexParents);
  CHECK(trex.layers[0].in_slots == 29);
  CHECK(trex.layers[0].out_slots == 16);
  CHECK(dog.final_slots == trex.final_slots);
}

TEST_CASE("a neighbourhood holds the edges within distance 2, by hand") {
  const TopologyPlan p = plan(kDogParents);
  // Slot 4 is the edge Head(4) -> site(5). Distance 1: Neck->Head (slot 3). Distance 2: edges at
  // the Neck (joint 3): Spine1->Neck (2), Neck->LeftShoulder (5), Neck->RightShoulder (10).
  CHECK(p.layers[0].neighbours[4] == std::vector<int>{2, 3, 4, 5, 10});
  // Slot 9 is LeftHand(9) -> site(10): only its own chain reaches it within 2.
  CHECK(p.layers[0].neighbours[9] == std::vector<int>{7, 8, 9});
}

TEST_CASE("the fixed global slot reads exactly the edges touching the root") {
  const TopologyPlan p = plan(kDogParents);
  // Root edges: Spine (slot 0), LeftUpLeg (15), RightUpLeg (19), Tail (23), velocity (26).
  CHECK(p.layers[0].neighbours[27] == std::vector<int>{0, 15, 19, 23, 26, 27});
  CHECK(has(p.layers[0].neighbours[15], 27));
  CHECK_FALSE(has(p.layers[0].neighbours[1], 27));  // Spine -> Spine1 does not touch the root
}

TEST_CASE("the released global slot copies edge 0's neighbourhood") {
  TopologyOptions o;
  o.global = GlobalNeighbourhood::kReleased;
  const TopologyPlan p = plan(kDogParents, o);
  CHECK(p.layers[0].neighbours[27] == std::vector<int>{0, 1, 2, 15, 16, 19, 20, 23, 24, 26, 27});
  CHECK(has(p.layers[0].neighbours[1], 27));
}

TEST_CASE("layer 0 pools pairs along chains and keeps an odd chain's first edge alone") {
  const TopologyPlan p = plan(kDogParents);
  const auto& g = p.layers[0].pool_groups;
  // Spine chain has 3 edges (slots 0, 1, 2): {0}, {1, 2}. The left arm has 5 (5..9): {5}, {6,7}, {8,9}.
  CHECK(g[0] == std::vector<int>{0});
  CHECK(g[1] == std::vector<int>{1, 2});
  CHECK(g[2] == std::vector<int>{3, 4});
  CHECK(g[3] == std::vector<int>{5});
  CHECK(g[4] == std::vector<int>{6, 7});
  CHECK(g[5] == std::vector<int>{8, 9});
  CHECK(g[15] == std::vector<int>{26});  // the velocity edge is a chain of one
  CHECK(g[16] == std::vector<int>{27});  // the global slot stays alone
}

TEST_CASE("the last layer collapses every chain of the pooled skeleton to one slot") {
  const TopologyPlan p = plan(kDogParents);
  const auto& g = p.layers[1].pool_groups;
  REQUIRE(g.size() == 9);
  CHECK(g[0] == std::vector<int>{0, 1});     // spine
  CHECK(g[1] == std::vector<int>{2});        // neck-head
  CHECK(g[2] == std::vector<int>{3, 4, 5});  // left front leg
  CHECK(g[7] == std::vector<int>{15});       // velocity
  CHECK(g[8] == std::vector<int>{16});       // global
}

TEST_CASE("every input slot of a layer belongs to exactly one pool group") {
  for (const auto& parents : {kDogParents, kTrexParents}) {
    const TopologyPlan p = plan(parents);
    for (const auto& layer : p.layers) {
      std::vector<int> seen(static_cast<size_t>(layer.in_slots), 0);
      for (const auto& group : layer.pool_groups)
        for (int s : group) ++seen[s];
      CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
    }
  }
}

TEST_CASE("chain_continues joins a spine split by an extra branch into one last-layer chain") {
  // root 0 -> 1 -> 2 -> {3 (leg), 4 -> 5 (arm)}: joint 2 branches, so without the option the
  // spine (0->1, 1->2) and 2->4->5 are separate chains; continuing through joint 4 joins them.
  const std::vector<int> parents = {-1, 0, 1, 2, 2, 4, 0};
  const TopologyPlan split = plan(parents, {GlobalNeighbourhood::kFixed, 1, 2, {}});
  const TopologyPlan joined = plan(parents, {GlobalNeighbourhood::kFixed, 1, 2, {4}});
  CHECK(split.final_slots == 5);  // {0,1}, {2}, {3,4}, {5}, global
  CHECK(joined.final_slots == 4);
  // Kids are walked in index order, so the leg {2} ends first and the joined spine follows.
  CHECK(joined.layers[0].pool_groups[0] == std::vector<int>{2});
  CHECK(joined.layers[0].pool_groups[1] == std::vector<int>{0, 1, 3, 4});
}

TEST_CASE("plan_topology rejects a parent that does not come before its child") {
  auto r = plan_topology({-1, 0, 3, 1});
  REQUIRE_FALSE(r);
  CHECK(r.message().find("bad parent of joint 2") != std::string::npos);
  CHECK_FALSE(plan_topology({0, 0}));
  CHECK_FALSE(plan_topology({-1}));
}

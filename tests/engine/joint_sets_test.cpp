// Joint sets over a skeleton: a joint with its ancestors, and what hangs strictly below a joint.
#include <doctest/doctest.h>

#include <vector>

#include "engine/skeleton.h"

using namespace p2m::engine;

TEST_CASE("joints_and_ancestors and joints_below on a branching skeleton, by hand") {
  SkeletonDesc d;  // hips -> leg -> foot -> toe; hips -> spine -> head; spine -> arm
  d.names = {"hips", "leg", "foot", "toe", "spine", "head", "arm"};
  d.parents = {-1, 0, 1, 2, 0, 4, 4};
  d.rest_offsets = {{0, 1, 0}, {0, -0.5, 0}, {0, -0.5, 0}, {0, 0, 0.1}, {0, 0.3, 0}, {0, 0.2, 0.1}, {0.2, 0, 0}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  CHECK(joints_and_ancestors(*sk, {2}) == std::vector<unsigned char>{1, 1, 1, 0, 0, 0, 0});
  CHECK(joints_and_ancestors(*sk, {3, 6}) == std::vector<unsigned char>{1, 1, 1, 1, 1, 0, 1});
  CHECK(joints_and_ancestors(*sk, {}) == std::vector<unsigned char>(7, 0));
  CHECK(joints_below(*sk, {2}) == std::vector<unsigned char>{0, 0, 0, 1, 0, 0, 0});
  CHECK(joints_below(*sk, {4}) == std::vector<unsigned char>{0, 0, 0, 0, 0, 1, 1});
  CHECK(joints_below(*sk, {0}) == std::vector<unsigned char>{0, 1, 1, 1, 1, 1, 1});
  CHECK(joints_below(*sk, {1, 2}) == std::vector<unsigned char>{0, 0, 1, 1, 0, 0, 0});  // a top below another top
}

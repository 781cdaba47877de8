// The tests' own helper for real data: a missing file is named with its origin in one line.
#include <doctest/doctest.h>

#include "tests/test_paths.h"

using p2m::test::shared_data_problem;

TEST_CASE("a missing shared data file is named with where it comes from, in one line") {
  const std::string line = shared_data_problem("dog/D1_no_such_clip.bvh");
  CHECK(line == "missing shared data file " + std::string(P2M_SHARED_DATA_DIR) +
                    "/dog/D1_no_such_clip.bvh (MANN dog motion capture (AI4Animation, SIGGRAPH 2018); see "
                    "docs/data.md to obtain it)");
  CHECK(shared_data_problem("gltf/Nothing.glb").find("Khronos glTF Sample Models") != std::string::npos);
  CHECK(shared_data_problem("elsewhere/x.bvh").find("an unknown source") != std::string::npos);
}

TEST_CASE("a present shared data file has no problem") {
  CHECK(shared_data_problem("dog/D1_010_KAN01_002.bvh").empty());
}

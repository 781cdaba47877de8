// Where tests find real data (../shared/data), their own fixtures and the built binaries.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace p2m::test {

// Where a file of ../shared/data comes from, by its folder and name prefix (docs/data.md has
// the whole table, the licences and how to obtain each).
inline const char* shared_data_origin(const std::string& rel) {
  struct Origin {
    const char* prefix;
    const char* what;
  };
  static const Origin kOrigins[] = {
      {"dog/pan_", "PAN retargeting code's reference frame of the MANN dog"},
      {"dog/", "MANN dog motion capture (AI4Animation, SIGGRAPH 2018)"},
      {"zoo/ganimator_", "GANimator's data, from Truebones"},
      {"zoo/truebones_", "Truebones Zoo"},
      {"human/cmu_", "CMU Graphics Lab Motion Capture Database"},
      {"human/lafan1_", "Ubisoft La Forge LaFAN1"},
      {"human/mixamo_", "Mixamo, from GANimator's data"},
      {"human/xia_", "Xia et al. style dataset, from GANimator's data"},
      {"human/pan_", "PAN retargeting code's reference frame of LaFAN1"},
      {"gltf/", "Khronos glTF Sample Models"},
  };
  for (const Origin& o : kOrigins)
    if (rel.rfind(o.prefix, 0) == 0) return o.what;
  return "an unknown source";
}

// Empty when the real data file `rel` exists; else the one line that says which file is
// missing and where it comes from.
inline std::string shared_data_problem(const std::string& rel) {
  const std::string path = std::string(P2M_SHARED_DATA_DIR) + "/" + rel;
  if (std::filesystem::exists(path)) return {};
  return "missing shared data file " + path + " (" + shared_data_origin(rel) + "; see docs/data.md to obtain it)";
}

// The path of a real data file. A missing file ends the test program with that one line: every
// test that needs it fails saying so, not with a parse error further on.
inline std::string shared_data(const std::string& rel) {
  if (const std::string problem = shared_data_problem(rel); !problem.empty()) {
    std::fprintf(stderr, "%s\n", problem.c_str());
    std::exit(1);
  }
  return std::string(P2M_SHARED_DATA_DIR) + "/" + rel;
}
inline std::string fixture(const std::string& rel) { return std::string(P2M_TEST_DATA_DIR) + "/" + rel; }
inline std::string binary(const std::string& name) { return std::string(P2M_BINARY_DIR) + "/bin/" + name; }
inline std::string source_path(const std::string& rel) { return std::string(P2M_SOURCE_DIR) + "/" + rel; }

}  // namespace p2m::test

// libmeshoptimizer opened with dlopen on first use, like libOSMesa (engine/offscreen/osmesa_library.h):
// it is a C++ library, and linking it would load libstdc++ into every p2m process, rendering or
// not. Only the mesh level-of-detail builder (mesh_lod.h) uses it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::render {

// The entry points we use, with meshoptimizer.h's signatures (0.18).
struct MeshoptApi {
  std::size_t (*simplify)(unsigned* destination, const unsigned* indices, std::size_t index_count, const float* positions,
                          std::size_t vertex_count, std::size_t positions_stride, std::size_t target_index_count,
                          float target_error, unsigned options, float* result_error) = nullptr;
  float (*simplify_scale)(const float* positions, std::size_t vertex_count, std::size_t positions_stride) = nullptr;
};

// meshopt_SimplifyLockBorder: vertices on an open border stay, so parts drawn apart do not crack.
inline constexpr unsigned kMeshoptLockBorder = 1u;

// Loads the library once per process (thread-safe) and never unloads it. Fails with one line naming
// the library and the loader's reason when it is missing or incomplete.
Result<const MeshoptApi*> meshopt_api();

// One attempt with the given library names, tried in order. For tests of the failure path.
Result<MeshoptApi> load_meshopt(const std::vector<std::string>& names);

}  // namespace p2m::render

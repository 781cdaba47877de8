// Building and choosing levels of detail (mesh_lod.h).
#include "engine/render/mesh_lod.h"

#include <cmath>

namespace p2m::render {

std::vector<LodLevel> build_lod_levels(const MeshoptApi& api, std::span<const float> positions,
                                       std::span<const std::uint32_t> indices) {
  std::vector<LodLevel> levels;
  levels.push_back({0.0f, std::vector<std::uint32_t>(indices.begin(), indices.end())});
  const std::size_t vertex_count = positions.size() / 3;
  if (vertex_count == 0) return levels;
  // meshoptimizer's errors are relative to this extent; ours are in bind-space units.
  const float scale = api.simplify_scale(positions.data(), vertex_count, 3 * sizeof(float));
  while (static_cast<int>(levels.size()) < kLodMaxLevels) {
    const std::vector<std::uint32_t>& previous = levels.back().indices;
    if (previous.size() / 3 < static_cast<std::size_t>(kLodMinTriangles)) break;
    std::vector<std::uint32_t> coarser(previous.size());
    float relative_error = 0.0f;
    const std::size_t kept =
        api.simplify(coarser.data(), previous.data(), previous.size(), positions.data(), vertex_count, 3 * sizeof(float),
                     previous.size() / 6 * 3, kLodMaxRelativeError, kMeshoptLockBorder, &relative_error);
    if (kept == 0 || 4 * kept > 3 * previous.size()) break;
    // Each level is simplified from the one before, so its error adds to that level's.
    const float error = levels.back().error + kLodSagAllowance * relative_error * scale;
    if (!(error <= kLodMaxRelativeError * scale)) break;
    coarser.resize(kept);
    levels.push_back({error, std::move(coarser)});
  }
  return levels;
}

int choose_lod_level(std::span<const float> errors, float px_per_unit) {
  if (!std::isfinite(px_per_unit) || px_per_unit < 0.0f) return 0;
  int chosen = 0;
  for (int l = 1; l < static_cast<int>(errors.size()); ++l)
    if (errors[static_cast<std::size_t>(l)] * px_per_unit <= kLodMaxErrorPx) chosen = l;
  return chosen;
}

}  // namespace p2m::render

// Building and choosing levels of detail (mesh_lod.h).
#include "engine/render/mesh_lod.h"

#include <cmath>

#include <glm/glm.hpp>

namespace p2m::render {
namespace {

float mean_triangle_area(std::span<const float> positions, const std::vector<std::uint32_t>& indices) {
  if (indices.empty()) return 0.0f;
  const auto at = [&](std::uint32_t i) { return glm::vec3(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]); };
  double sum = 0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::vec3 a = at(indices[t]);
    sum += 0.5 * glm::length(glm::cross(at(indices[t + 1]) - a, at(indices[t + 2]) - a));
  }
  return static_cast<float>(sum / static_cast<double>(indices.size() / 3));
}

}  // namespace

std::vector<LodLevel> build_lod_levels(const MeshoptApi& api, std::span<const float> positions,
                                       std::span<const std::uint32_t> indices) {
  std::vector<LodLevel> levels;
  levels.push_back({{}, std::vector<std::uint32_t>(indices.begin(), indices.end())});
  levels[0].stats.triangle_area = mean_triangle_area(positions, levels[0].indices);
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
    const float error = levels.back().stats.error + kLodSagAllowance * relative_error * scale;
    if (!(error <= kLodMaxRelativeError * scale)) break;
    coarser.resize(kept);
    const float area = mean_triangle_area(positions, coarser);
    levels.push_back({{error, area}, std::move(coarser)});
  }
  return levels;
}

int choose_lod_level(std::span<const LodStats> levels, float px_per_unit) {
  if (!std::isfinite(px_per_unit) || px_per_unit < 0.0f) return 0;
  int chosen = 0;
  for (int l = 1; l < static_cast<int>(levels.size()); ++l) {
    const LodStats& s = levels[static_cast<std::size_t>(l)];
    if (s.error * px_per_unit <= kLodMaxErrorPx && s.triangle_area * px_per_unit * px_per_unit <= kLodMaxTrianglePixels) chosen = l;
  }
  return chosen;
}

}  // namespace p2m::render

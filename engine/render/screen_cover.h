// Where a scene's geometry can land on screen, in GL window coordinates (x and y from the bottom
// left, ends exclusive), so the renderer resolves and redraws only there. Conservative: every
// flat vertex, every instance's box and every mesh's bounds projected, plus two pixels for lines
// and multisample footprints; the whole viewport when something reaches behind the near plane or
// a mesh has no bounds.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "engine/render/scene.h"

namespace p2m::render {

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool operator==(const PixelRect&) const = default;
};

// Rows per band of content_bands: llvmpipe's tile height, so a band's blit bins into whole rows of
// tiles.
inline constexpr int kCoverBandRows = 64;

// Per band of kCoverBandRows rows (the top one may be shorter), from the bottom: the x-range the
// geometry crossing those rows can touch, as narrow as the convex hull of each piece allows (a
// stage seen in perspective is a trapezoid, its bounding box nearly twice its area). Bands that
// nothing crosses are left out; consecutive bands with the same x-range come as one rectangle.
std::vector<PixelRect> content_bands(const Scene& scene, const glm::mat4& view_proj, int width, int height);

// The bounding rectangle of the meshes alone: where a mesh can hide a bone. Empty without meshes.
PixelRect mesh_rect(const Scene& scene, const glm::mat4& view_proj, int width, int height);

}  // namespace p2m::render

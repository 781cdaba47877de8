// Levels of detail for skinned meshes. A dense mesh drawn small has triangles of a few square
// pixels each (BrainStem at 1280x720 beside a second creature: ~4), and llvmpipe's cost goes by
// triangles (BrainStem: 61 666 of them, the mesh pass ~10 of a 4x MSAA frame's ~20 ms; halving them
// saves ~4 ms a frame), while the picture cannot show detail finer than a pixel. So each draw batch
// keeps coarser copies of its triangles (meshoptimizer's edge-collapse simplification; it keeps a
// subset of the vertices, so their normals, uvs and skin weights stay valid), and the renderer draws
// the coarsest whose surface error, projected at the mesh's nearest point, is within a pixel, and
// whose triangles stay small on screen: the lighting is per vertex, and interpolated over larger
// triangles it shows (CesiumMan, below).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/render/meshopt_library.h"

namespace p2m::render {

inline constexpr float kLodMaxErrorPx = 1.0f;  // on screen: the detail a pixel cannot show anyway
// A coarser level only while its triangles average at most this many square pixels of surface on
// screen (about 3 x 3 pixels). Calibrated on the picture test (tests/render/mesh_lod_render_test.cpp):
// CesiumMan's half-resolution level at 27 px^2 a triangle changes its shading more than a quarter-
// pixel pan of the camera does, at 6.7 px^2 less; BrainStem's at 3-7 px^2 passes.
inline constexpr float kLodMaxTrianglePixels = 10.0f;
// Coarser than this share of the mesh's extent is within a pixel only below ~50 pixels tall, where
// a frame's cost is no longer its triangles.
inline constexpr float kLodMaxRelativeError = 0.02f;
inline constexpr int kLodMaxLevels = 6;         // full mesh included: 1/32 of the triangles at the last
inline constexpr int kLodMinTriangles = 64;     // a batch this small is not simplified further
// meshoptimizer's error is the kept vertices' distance to the planes of the triangles they replace;
// on a curved surface the middle of a coarser triangle sags further, up to about twice as far
// (a fine sphere, tests/render/mesh_lod_test.cpp). Levels state their error with this allowance.
inline constexpr float kLodSagAllowance = 2.0f;

struct LodStats {
  float error = 0;          // how far the surface may move from the full one, bind-space units (0: full)
  float triangle_area = 0;  // mean surface area of a triangle, bind-space units squared
};

struct LodLevel {
  LodStats stats;
  std::vector<std::uint32_t> indices;  // triangles into the same vertices
};

// The batch's full triangles as level 0, then coarser levels, each about half the triangles of the
// one before and with a larger error; it stops when a level would save less than a quarter, exceed
// kLodMaxRelativeError of the extent of `positions` (3 floats per vertex), or reach the limits
// above. Borders stay where they are (separate batches of one mesh meet without cracks).
std::vector<LodLevel> build_lod_levels(const MeshoptApi& api, std::span<const float> positions,
                                       std::span<const std::uint32_t> indices);

// The coarsest level whose error stays within kLodMaxErrorPx and whose triangles within
// kLodMaxTrianglePixels at `px_per_unit` pixels per bind-space unit (levels[0] is the full mesh,
// then coarser ones). A non-finite scale draws the full mesh.
int choose_lod_level(std::span<const LodStats> levels, float px_per_unit);

}  // namespace p2m::render

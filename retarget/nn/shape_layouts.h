// Tensor shapes as layouts (internal to p2m_nn): the shape and elementwise ops walk a tensor of any rank
// as four axes, or as the three around one axis.
#pragma once

#include <array>
#include <cstdint>

#include "retarget/nn/layout.h"
#include "retarget/nn/tensor.h"

namespace p2m::nn {

// `shape` left-padded to four axes with extents of 1, row-major.
inline Layout<4> padded4(const char* name, const Shape& shape) {
  std::array<int64_t, 4> e{1, 1, 1, 1};
  for (int i = 0; i < shape.rank; ++i) e[4 - shape.rank + i] = shape[i];
  return Layout<4>::row_major(name, e[0], e[1], e[2], e[3]);
}

// `small`, which broadcasts to `big`, seen over big's four axes: small's own strides, and 0 along every
// axis where small has extent 1, so that its elements repeat there.
inline Layout<4> broadcast4(const char* name, const Shape& small, const Shape& big) {
  const Layout<4> s = padded4(name, small), b = padded4(name, big);
  std::array<int64_t, 4> extents{}, strides{};
  for (int a = 0; a < 4; ++a) {
    extents[a] = b.extent(a);
    strides[a] = s.extent(a) == 1 ? 0 : s.stride(a);
  }
  return Layout<4>::strided(name, extents, strides);
}

// `shape` collapsed around `axis` into [outer, n, inner], row-major: the view of the ops along one axis.
inline Layout<3> around_axis(const char* name, const Shape& shape, int axis) {
  int64_t outer = 1, inner = 1;
  for (int i = 0; i < axis; ++i) outer *= shape[i];
  for (int i = axis + 1; i < shape.rank; ++i) inner *= shape[i];
  return Layout<3>::row_major(name, outer, shape[axis], inner);
}

}  // namespace p2m::nn

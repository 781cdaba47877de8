// An FK of the tests' own, independent of engine::ForwardKinematicsJob: world matrices and positions by
// explicit 3x3 products, parents first. Cleanup tests check the engine's results against it.
#pragma once

#include <vector>

#include "engine/math.h"
#include "engine/motion.h"
#include "engine/skeleton.h"

namespace p2m::test {

inline std::vector<engine::Vec3> matrix_fk(const engine::Skeleton& sk, const engine::Motion& m, int frame) {
  const int n = sk.joint_count();
  std::vector<engine::Mat3> rot(static_cast<size_t>(n));
  std::vector<engine::Vec3> pos(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const engine::Mat3 local = engine::to_matrix(m.rotation(frame, j));
    const int p = sk.parent(j);
    rot[j] = p < 0 ? local : rot[p] * local;
    pos[j] = p < 0 ? m.translation(frame, j) : pos[p] + rot[p] * m.translation(frame, j);
  }
  return pos;
}

}  // namespace p2m::test

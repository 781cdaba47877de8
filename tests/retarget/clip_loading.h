// Loads a real clip from ../shared/data for the retarget tests, failing the test on error.
// BVH: the file's clip; glTF/GLB: the first animation, or the rest pose when there is none.
// Also: a motion turned about the up axis (Y), as if recorded facing elsewhere.
#pragma once

#include <doctest/doctest.h>

#include <string>

#include "engine/clip_io.h"
#include "engine/math.h"
#include "tests/test_paths.h"

namespace p2m::test {

inline engine::Clip load_shared_clip(const std::string& rel) {
  auto clip = engine::load_clip(shared_data(rel));
  REQUIRE_MESSAGE(clip, clip.message());
  return std::move(*clip);
}

// `m` turned about +Y by `angle` radians in world space: the root's rotation and path premultiplied.
inline engine::Motion turned_about_up(const engine::Skeleton& sk, const engine::Motion& m, double angle) {
  const engine::Quat turn = engine::axis_angle({0, 1, 0}, angle);
  engine::MotionDesc d = m.desc();
  for (int t = 0; t < d.frame_count; ++t) {
    const size_t i = static_cast<size_t>(t) * d.joint_count;
    d.local_rotations[i] = turn * d.local_rotations[i];
    d.local_translations[i] = engine::rotate(turn, d.local_translations[i]);
  }
  auto out = engine::Motion::build(std::move(d), sk);
  REQUIRE_MESSAGE(out, out.message());
  return std::move(*out);
}

}  // namespace p2m::test

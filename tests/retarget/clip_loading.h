// Loads a real clip from ../shared/data for the retarget tests, failing the test on error.
// BVH: the file's clip; glTF/GLB: the first animation, or the rest pose when there is none.
#pragma once

#include <doctest/doctest.h>

#include <string>

#include "engine/clip_io.h"
#include "tests/test_paths.h"

namespace p2m::test {

inline engine::Clip load_shared_clip(const std::string& rel) {
  auto clip = engine::load_clip(shared_data(rel));
  REQUIRE_MESSAGE(clip, clip.message());
  return std::move(*clip);
}

}  // namespace p2m::test

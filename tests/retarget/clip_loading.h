// Loads a real clip from ../shared/data for the retarget tests, failing the test on error.
// BVH: the file's clip; glTF/GLB: the first animation, or the rest pose when there is none.
#pragma once

#include <doctest/doctest.h>

#include <string>

#include "engine/bvh_reader.h"
#include "engine/gltf_reader.h"
#include "tests/test_paths.h"

namespace p2m::test {

inline engine::Clip load_shared_clip(const std::string& rel) {
  const std::string path = shared_data(rel);
  if (rel.size() > 4 && rel.substr(rel.size() - 4) == ".bvh") {
    auto clip = engine::read_bvh_file(path);
    REQUIRE_MESSAGE(clip, clip.message());
    return std::move(*clip);
  }
  auto asset = engine::read_gltf_file(path);
  REQUIRE_MESSAGE(asset, asset.message());
  if (!asset->animations.empty()) return std::move(asset->animations.front());
  engine::Clip rest;
  rest.source = path;
  rest.name = "rest";
  rest.skeleton = asset->skeleton;
  rest.motion = asset->rest_pose;
  return rest;
}

}  // namespace p2m::test

// Pixel checks shared by the offscreen render tests, and keeping failed renders as artifacts.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <doctest/doctest.h>
#include <glm/glm.hpp>

#include "engine/clip_io.h"
#include "engine/gltf_mesh.h"
#include "engine/render/image.h"
#include "engine/render/scene.h"
#include "engine/render/scene_builder.h"
#include "tests/test_paths.h"

namespace p2m::test {

// Saves the picture under <build>/test-artifacts/NAME.png and returns the path.
inline std::string keep_artifact(const render::Image& image, const std::string& name) {
  const std::string dir = std::string(P2M_BINARY_DIR) + "/test-artifacts";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name + ".png";
  const Status s = render::write_png(path, image);
  return s ? path : "(could not save: " + s.message() + ")";
}

// A glTF clip of ../shared/data with its skinned mesh attached to its track (common height, +Y up).
struct MeshedClip {
  engine::Clip clip;
  std::shared_ptr<const engine::SkinnedMesh> mesh;
  render::ClipTrack track;
};

// `animation` empty: the file's first. Fails the test case when the file does not load.
inline MeshedClip load_meshed_clip(const std::string& shared_path, const std::string& animation = {}) {
  MeshedClip out;
  engine::LoadOptions lo;
  lo.gltf_animation = animation;
  auto clip = engine::load_clip(shared_data(shared_path), lo);
  REQUIRE_MESSAGE(clip, clip.message());
  auto mesh = engine::read_gltf_mesh(shared_data(shared_path));
  REQUIRE_MESSAGE(mesh, mesh.message());
  out.clip = std::move(*clip);
  out.mesh = std::make_shared<engine::SkinnedMesh>(std::move(*mesh));
  auto t = render::make_clip_track(out.clip, render::DisplayScale::kCommonHeight, engine::UpAxis::Y);
  REQUIRE_MESSAGE(t, t.message());
  out.track = std::move(*t);
  REQUIRE(render::attach_mesh(out.track, out.clip, out.mesh));
  return out;
}

inline bool near_colour(const std::uint8_t* p, glm::vec4 c, int tolerance) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(static_cast<int>(p[i]) - static_cast<int>(std::lround(c[i] * 255))) > tolerance) return false;
  return true;
}

// A lit shade of `colour`: same dominant channel and the same ordering of the others, clearly
// saturated (the ground, grid and background are neutral greys).
inline bool is_shade_of(const std::uint8_t* p, glm::vec4 colour) {
  const int r = p[0], g = p[1], b = p[2];
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx - mn < 30) return false;
  const auto arg = [](float a, float b2, float c, bool want_max) {
    if (want_max) return a >= b2 && a >= c ? 0 : (b2 >= c ? 1 : 2);
    return a <= b2 && a <= c ? 0 : (b2 <= c ? 1 : 2);
  };
  const float fr = static_cast<float>(r), fg = static_cast<float>(g), fb = static_cast<float>(b);
  return arg(colour.r, colour.g, colour.b, true) == arg(fr, fg, fb, true) &&
         arg(colour.r, colour.g, colour.b, false) == arg(fr, fg, fb, false);
}

// Whether any pixel within `radius` of `centre` satisfies `pred`.
template <class Pred>
bool any_pixel_near(const render::Image& im, glm::vec2 centre, float radius, Pred pred) {
  const int x0 = static_cast<int>(std::floor(centre.x - radius)), x1 = static_cast<int>(std::ceil(centre.x + radius));
  const int y0 = static_cast<int>(std::floor(centre.y - radius)), y1 = static_cast<int>(std::ceil(centre.y + radius));
  for (int y = std::max(0, y0); y <= std::min(im.height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(im.width - 1, x1); ++x) {
      const float dx = x + 0.5f - centre.x, dy = y + 0.5f - centre.y;
      if (dx * dx + dy * dy <= radius * radius && pred(im.pixel(x, y))) return true;
    }
  return false;
}

}  // namespace p2m::test

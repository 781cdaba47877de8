// Offscreen renders of the Fox's skinned mesh (OSMesa) checked structurally: every vertex of our
// CPU skinning, projected with the camera, lands on mesh pixels; without the mesh those places
// show the ground; the fur is the texture's orange. A failing render is kept as an artifact.
#include <doctest/doctest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/clip_io.h"
#include "engine/gltf_mesh.h"
#include "engine/offscreen/offscreen_renderer.h"
#include "engine/render/scene_builder.h"
#include "engine/skinning.h"
#include "tests/render/render_check.h"
#include "tests/test_paths.h"

using namespace p2m;
using namespace p2m::render;

namespace {

constexpr int kWidth = 320, kHeight = 240;

using Fox = test::MeshedClip;

const Fox& fox() {
  static const Fox f = test::load_meshed_clip("gltf/Fox.glb", "Walk");
  return f;
}

offscreen::OffscreenRenderer& renderer() {
  static std::optional<offscreen::OffscreenRenderer> r;
  if (!r) {
    auto made = offscreen::OffscreenRenderer::create(kWidth, kHeight);
    REQUIRE_MESSAGE(made, made.message());
    r.emplace(std::move(*made));
  }
  return *r;
}

struct Shot {
  Camera camera;
  Image image;
  glm::vec3 offset{0};
};

// The layout and camera are always the mesh's, so shots of one frame differ only in content.
Shot render_fox(int frame, bool mesh, bool bones, offscreen::OffscreenRenderer& r = renderer(), bool resolve_whole = false) {
  const Fox& f = fox();
  SceneOptions o;
  o.trajectories = false;
  o.contacts = false;
  const Layout layout = layout_side_by_side({{&f.track, frame, frame}}, o);
  o.stage = layout.stage;
  o.mesh = mesh;
  o.bones = bones;
  Shot s;
  s.offset = layout.offsets[0];
  Scene scene = build_scene({{&f.track, frame, s.offset, track_colour(0)}}, o);
  s.camera.frame(layout.view, static_cast<float>(kWidth) / kHeight);
  if (resolve_whole) {
    // A triangle behind the eye draws nothing but cannot be bounded on screen (screen_cover.h):
    // the renderer then resolves the whole frame.
    const glm::vec3 behind = s.camera.eye() + (s.camera.eye() - s.camera.target);
    for (int k = 0; k < 3; ++k) scene.ground_triangles.push_back({behind, glm::vec4(1, 0, 1, 1)});
  }
  auto image = r.render(scene, s.camera);
  REQUIRE_MESSAGE(image, image.message());
  s.image = std::move(*image);
  return s;
}

// Fraction of the Fox's skinned vertices (our CPU skinning, projected with the camera) with a
// pixel within 1.5 px that `shot` changed from the empty stage `bare`. Colours do not matter:
// the Fox's black nose is as dark as the background.
double covered_fraction(const Shot& shot, const Shot& bare, int frame) {
  const Fox& f = fox();
  const std::vector<engine::Vec3> world = engine::skinned_positions(*f.mesh, f.clip.skeleton, f.clip.motion, frame);
  int covered = 0;
  for (const engine::Vec3& p : world) {
    const glm::vec4 d = f.track.display_from_file * glm::vec4(p.x, p.y, p.z, 1);
    const glm::vec2 px = shot.camera.project(glm::vec3(d) + shot.offset, kWidth, kHeight);
    covered += test::any_pixel_near(shot.image, px, 1.5f, [&](const std::uint8_t* q) {
      const std::uint8_t* b = &bare.image.rgba[static_cast<size_t>(q - shot.image.rgba.data())];
      return std::abs(q[0] - b[0]) + std::abs(q[1] - b[1]) + std::abs(q[2] - b[2]) > 12;
    });
  }
  return static_cast<double>(covered) / static_cast<double>(world.size());
}

}  // namespace

TEST_CASE("the Fox's mesh covers every projected skinned vertex, at a rest-like and a mid-stride frame") {
  for (int frame : {0, 9}) {
    CAPTURE(frame);
    const Shot s = render_fox(frame, true, false);
    const double covered = covered_fraction(s, render_fox(frame, false, false), frame);
    if (covered < 1.0) MESSAGE("kept: " << test::keep_artifact(s.image, "fox_mesh_" + std::to_string(frame)));
    CHECK(covered == 1.0);
  }
}

TEST_CASE("without the mesh the same vertices fall mostly on the bare stage") {
  // The check above can fail: the bones alone change few of those pixels.
  CHECK(covered_fraction(render_fox(9, false, true), render_fox(9, false, false), 9) < 0.6);
}

TEST_CASE("the fur shows the base colour texture's orange") {
  const Shot s = render_fox(9, true, false);
  int orange = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const std::uint8_t* p = s.image.pixel(x, y);
      orange += p[0] > 120 && p[0] > p[1] + 40 && p[1] > p[2] + 15;
    }
  if (orange < 500) MESSAGE("kept: " << test::keep_artifact(s.image, "fox_fur"));
  CHECK(orange >= 500);
}

TEST_CASE("timing the passes names each pass of a mesh scene and leaves the picture as it is") {
  render::RendererOptions timed;
  timed.time_passes = true;
  auto made = offscreen::OffscreenRenderer::create(kWidth, kHeight, timed);
  REQUIRE_MESSAGE(made, made.message());
  const Shot s = render_fox(9, true, true, *made);
  std::vector<std::string> names;
  for (const PassTime& p : made->renderer().pass_times()) {
    names.push_back(p.name);
    CHECK(p.cpu_ms >= 0);
    CHECK(p.caller_ms >= 0);
  }
  CHECK(names == std::vector<std::string>{"clear", "ground", "meshes", "skeletons", "hidden_skeletons", "resolve"});
  CHECK(renderer().renderer().pass_times().empty());
  CHECK(s.image.rgba == render_fox(9, true, true).image.rgba);
}

TEST_CASE("resolving the bands the mesh scene drew in gives the picture a whole-frame resolve gives") {
  const Shot banded = render_fox(9, true, true);
  const Shot whole = render_fox(9, true, true, renderer(), true);
  int differing = 0;
  for (size_t i = 0; i < whole.image.rgba.size(); ++i) differing += whole.image.rgba[i] != banded.image.rgba[i];
  CHECK_MESSAGE(differing == 0, differing << " bytes differ; renders kept at " << test::keep_artifact(banded.image, "fox_bands")
                                          << " and " << test::keep_artifact(whole.image, "fox_whole"));
}

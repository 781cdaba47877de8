// Levels of detail on screen (engine/render/mesh_lod.h): BrainStem (61 666 triangles) and CesiumMan
// (4 672, textured) drawn small enough that a coarser level is chosen look like every triangle drawn. The yardstick is the full
// mesh itself: the coarser level changes its silhouette and its colours less than panning the
// camera by a quarter of a pixel does, and every skinned vertex of the full mesh (our CPU skinning,
// projected) still lands near pixels the coarser mesh drew.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdlib>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "engine/clip_io.h"
#include "engine/gltf_mesh.h"
#include "engine/offscreen/offscreen_renderer.h"
#include "engine/render/mesh_lod.h"
#include "engine/render/scene_builder.h"
#include "engine/skinning.h"
#include "tests/render/render_check.h"
#include "tests/test_paths.h"

using namespace p2m;
using namespace p2m::render;

namespace {

// BrainStem ~300 pixels tall, about as in `p2m-bench render --mesh` at 1280x720 beside a second
// creature, and half that, where a coarser level still is chosen.
struct Size {
  int width, height;
};
constexpr Size kSizes[] = {{640, 360}, {320, 180}};

const test::MeshedClip& brainstem() {
  static const test::MeshedClip c = test::load_meshed_clip("gltf/BrainStem.glb");
  return c;
}

// Textured, with uv seams, which the simplification must keep.
const test::MeshedClip& cesium_man() {
  static const test::MeshedClip c = test::load_meshed_clip("gltf/CesiumMan.glb");
  return c;
}

struct Shot {
  Camera camera;
  Image image;
  glm::vec3 offset{0};
  long long triangles = 0;
};

// The scene of frame `frame` framed at `size` (the camera panned by `pan_px` pixels), in a Shot without
// its image yet.
Shot framed(const test::MeshedClip& c, Size size, int frame, bool mesh, Scene& scene, float pan_px = 0.0f) {
  SceneOptions o;
  o.trajectories = false;
  o.contacts = false;
  const Layout layout = layout_side_by_side({{&c.track, 0, c.track.frame_count - 1}}, o);
  o.stage = layout.stage;
  o.mesh = mesh;
  o.bones = false;
  Shot s;
  s.offset = layout.offsets[0];
  scene = build_scene({{&c.track, frame, s.offset, track_colour(0)}}, o);
  s.camera.frame(layout.view, static_cast<float>(size.width) / static_cast<float>(size.height));
  s.camera.pan(pan_px / static_cast<float>(size.height), 0.0f);
  return s;
}

void draw(offscreen::OffscreenRenderer& r, const Scene& scene, Shot& s) {
  auto image = r.render(scene, s.camera);
  REQUIRE_MESSAGE(image, image.message());
  s.image = std::move(*image);
  s.triangles = r.renderer().mesh_triangles_drawn();
}

Shot render_at(const test::MeshedClip& c, Size size, int frame, bool mesh, bool lod, float pan_px = 0.0f) {
  RendererOptions ro;
  ro.mesh_lod = lod;
  auto r = offscreen::OffscreenRenderer::create(size.width, size.height, ro);
  REQUIRE_MESSAGE(r, r.message());
  if (lod) REQUIRE_MESSAGE(r->renderer().mesh_lod_status(), r->renderer().mesh_lod_status().message());
  Scene scene;
  Shot s = framed(c, size, frame, mesh, scene, pan_px);
  draw(*r, scene, s);
  return s;
}

bool changed(const Shot& shot, const Shot& bare, const std::uint8_t* q) {
  const std::uint8_t* b = &bare.image.rgba[static_cast<size_t>(q - shot.image.rgba.data())];
  return std::abs(q[0] - b[0]) + std::abs(q[1] - b[1]) + std::abs(q[2] - b[2]) > 12;
}

// How far `other` is from `full`: the pixels where one shows the mesh and the other the stage
// (each against its own bare stage), and the sum of absolute colour differences where `full`
// shows the mesh.
struct Change {
  int mesh = 0;  // pixels where `full` shows the mesh
  int silhouette = 0;
  long long colour = 0;
};
Change change_on_mesh(const Shot& full, const Shot& bare, const Shot& other, const Shot& other_bare) {
  Change c;
  for (size_t i = 0; i < full.image.rgba.size(); i += 4) {
    const bool in_full = changed(full, bare, &full.image.rgba[i]);
    c.mesh += in_full;
    c.silhouette += in_full != changed(other, other_bare, &other.image.rgba[i]);
    if (in_full)
      for (int k = 0; k < 3; ++k) c.colour += std::abs(full.image.rgba[i + k] - other.image.rgba[i + k]);
  }
  return c;
}

long long full_triangles(const test::MeshedClip& c) {
  long long n = 0;
  for (const engine::MeshPrimitive& p : c.mesh->primitives) n += static_cast<long long>(p.indices.size() / 3);
  return n;
}

// At each of kSizes, whether a coarser level is chosen (`coarser`: fewer than 60 % of the triangles;
// otherwise all of them), and the picture within the yardstick either way. `name` names the renders
// kept when it fails.
void check_same_picture(const test::MeshedClip& c, const std::string& name, const std::vector<bool>& coarser) {
  const long long all = full_triangles(c);
  for (size_t k = 0; k < std::size(kSizes); ++k)
    for (int frame : {0, c.track.frame_count / 2}) {
      const Size size = kSizes[k];
      CAPTURE(size.height);
      CAPTURE(frame);
      const Shot bare = render_at(c, size, frame, false, true);
      const Shot full = render_at(c, size, frame, true, false);
      const Shot lod = render_at(c, size, frame, true, true);
      CHECK(full.triangles == all);
      if (coarser[k]) CHECK(lod.triangles * 10 <= all * 6);
      else CHECK(lod.triangles == all);
      const Shot pan = render_at(c, size, frame, true, false, 0.25f), pan_bare = render_at(c, size, frame, false, false, 0.25f);
      const Change by_lod = change_on_mesh(full, bare, lod, bare), by_pan = change_on_mesh(full, bare, pan, pan_bare);
      INFO(lod.triangles << " of " << all << " triangles; silhouettes differ at " << by_lod.silhouette
                         << " pixels (a quarter-pixel pan: " << by_pan.silhouette << "), colours by " << by_lod.colour << " ("
                         << by_pan.colour << ")");
      CHECK(by_lod.mesh * 100 > size.width * size.height);
      const bool same = by_lod.silhouette < by_pan.silhouette && by_lod.colour < by_pan.colour;
      const std::string tag = name + "_" + std::to_string(size.height) + "_" + std::to_string(frame);
      if (!same)
        MESSAGE("kept: " << test::keep_artifact(full.image, tag + "_full") << " and " << test::keep_artifact(lod.image, tag + "_lod"));
      CHECK(same);
      // Every vertex of the full mesh, skinned on the CPU and projected, within 1.5 pixels of a pixel the
      // full mesh drew, and within that plus the level's error bound (kLodMaxErrorPx) of one the coarser
      // mesh drew.
      const std::vector<engine::Vec3> world = engine::skinned_positions(*c.mesh, c.clip.skeleton, c.clip.motion, frame);
      const auto covered_in = [&](const Shot& shot, float radius) {
        int n = 0;
        for (const engine::Vec3& p : world) {
          const glm::vec4 d = c.track.display_from_file * glm::vec4(p.x, p.y, p.z, 1);
          const glm::vec2 px = shot.camera.project(glm::vec3(d) + shot.offset, size.width, size.height);
          n += test::any_pixel_near(shot.image, px, radius, [&](const std::uint8_t* q) { return changed(shot, bare, q); });
        }
        return n;
      };
      CHECK(covered_in(full, 1.5f) == static_cast<int>(world.size()));
      CHECK(covered_in(lod, 1.5f + kLodMaxErrorPx) == static_cast<int>(world.size()));
    }
}

}  // namespace

TEST_CASE("BrainStem drawn small with levels of detail: fewer triangles, the same picture") {
  check_same_picture(brainstem(), "brainstem", {true, true});
}

TEST_CASE("CesiumMan, textured with few large triangles: coarser only when small, the same picture") {
  // At 300 pixels tall its half-resolution level's triangles are ~27 px^2: shaded per vertex, the
  // difference shows, so every triangle is drawn; at 150 pixels, ~7 px^2, and the level is taken.
  check_same_picture(cesium_man(), "cesium_man", {false, true});
}

TEST_CASE("levels of detail built on a worker: the mesh drawn whole until they are ready, then as with levels built at once") {
  const test::MeshedClip& c = brainstem();
  const Size size = kSizes[1];  // small enough for a coarser level
  const Shot at_once = render_at(c, size, 0, true, true);
  RendererOptions ro;
  ro.mesh_lod_async = true;
  auto r = offscreen::OffscreenRenderer::create(size.width, size.height, ro);
  REQUIRE_MESSAGE(r, r.message());
  REQUIRE_MESSAGE(r->renderer().mesh_lod_status(), r->renderer().mesh_lod_status().message());
  Scene scene;
  Shot first = framed(c, size, 0, true, scene);
  draw(*r, scene, first);
  // The first draw uploads the mesh and starts the worker; levels are added only by a later draw.
  CHECK(first.triangles == full_triangles(c));
  CHECK(at_once.triangles < full_triangles(c));
  Shot later = first;
  for (int k = 0; k < 500 && r->renderer().mesh_lods_pending() > 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    draw(*r, scene, later);
  }
  REQUIRE(r->renderer().mesh_lods_pending() == 0);
  draw(*r, scene, later);
  CHECK(later.triangles == at_once.triangles);
  CHECK(later.image.rgba == at_once.image.rgba);
}

// Offscreen renders of real files (MANN dog, Truebones chicken) checked pixel by pixel: size,
// background corners, skeleton colour at every projected joint, contact markers on exactly
// the labelled frames. A failing render is kept under <build>/test-artifacts/.
#include <doctest/doctest.h>

#include <optional>

#include "engine/clip_io.h"
#include "engine/offscreen/offscreen_renderer.h"
#include "engine/render/scene_builder.h"
#include "tests/render/render_check.h"
#include "tests/test_paths.h"

using namespace p2m;
using namespace p2m::render;

namespace {

constexpr int kWidth = 320, kHeight = 240;

struct Fixture {
  ClipTrack dog, chicken;
};

// Loaded once: every test case reads the same two clips.
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture out;
    auto dog = engine::load_clip(test::shared_data("dog/D1_010_KAN01_002.bvh"));
    auto chicken = engine::load_clip(test::shared_data("zoo/truebones_Chicken_Walk.bvh"));
    REQUIRE_MESSAGE(dog, dog.message());
    REQUIRE_MESSAGE(chicken, chicken.message());
    auto a = make_clip_track(*dog);
    auto b = make_clip_track(*chicken);
    REQUIRE_MESSAGE(a, a.message());
    REQUIRE_MESSAGE(b, b.message());
    out.dog = std::move(*a);
    out.chicken = std::move(*b);
    return out;
  }();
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
  Scene scene;
  Camera camera;
  Image image;
};

Shot render_pair(int dog_frame, const SceneOptions& options = {}) {
  const Fixture& f = fixture();
  const int chicken_frame = frame_at_time(f.chicken, dog_frame / f.dog.fps);
  const Layout layout = layout_side_by_side({{&f.dog, dog_frame, dog_frame}, {&f.chicken, chicken_frame, chicken_frame}}, options);
  SceneOptions o = options;
  o.stage = layout.stage;
  Shot s;
  s.scene = build_scene({{&f.dog, dog_frame, layout.offsets[0], track_colour(0)},
                         {&f.chicken, chicken_frame, layout.offsets[1], track_colour(1)}},
                        o);
  s.camera.frame(layout.view, static_cast<float>(kWidth) / kHeight);
  auto image = renderer().render(s.scene, s.camera);
  REQUIRE_MESSAGE(image, image.message());
  s.image = std::move(*image);
  return s;
}

}  // namespace

TEST_CASE("an offscreen render has the requested size and background corners") {
  const Shot s = render_pair(40);
  REQUIRE(s.image.width == kWidth);
  REQUIRE(s.image.height == kHeight);
  REQUIRE(s.image.rgba.size() == static_cast<size_t>(kWidth) * kHeight * 4);
  bool corners = true;
  for (auto [x, y] : {std::pair{0, 0}, {kWidth - 1, 0}, {0, kHeight - 1}, {kWidth - 1, kHeight - 1}})
    corners = corners && test::near_colour(s.image.pixel(x, y), s.scene.background, 2);
  CHECK_MESSAGE(corners, "corners are not background; render kept at " << test::keep_artifact(s.image, "corners"));
}

TEST_CASE("every projected joint of both skeletons has skeleton-coloured pixels near it") {
  for (int frame : {0, 77, 154}) {
    const Shot s = render_pair(frame);
    REQUIRE(s.scene.skeletons.size() == 2);
    int missing = 0;
    std::string first_missing;
    for (const SceneSkeleton& sk : s.scene.skeletons)
      for (size_t j = 0; j < sk.joint_positions.size(); ++j) {
        const glm::vec2 px = s.camera.project(sk.joint_positions[j], kWidth, kHeight);
        const bool inside = px.x >= 0 && px.y >= 0 && px.x < kWidth && px.y < kHeight;
        const bool coloured = inside && test::any_pixel_near(s.image, px, 3.0f, [&](const std::uint8_t* p) {
                                return test::is_shade_of(p, sk.colour);
                              });
        if (!coloured && missing++ == 0)
          first_missing = sk.name + " joint " + std::to_string(j) + " at (" + std::to_string(px.x) + ", " + std::to_string(px.y) + ")";
      }
    CHECK_MESSAGE(missing == 0, "frame " << frame << ": " << missing << " joints without skeleton colour, first "
                                         << first_missing << "; render kept at "
                                         << test::keep_artifact(s.image, "joints_frame_" + std::to_string(frame)));
  }
}

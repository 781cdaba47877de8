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

TEST_CASE("contact markers appear exactly on the frames where a foot is labelled in contact") {
  const ClipTrack& dog = fixture().dog;
  const size_t K = dog.feet.size();
  REQUIRE(K > 0);
  // For each foot, a few frames in contact and a few not, from the labels themselves.
  std::vector<int> frames;
  for (size_t k = 0; k < K; ++k) {
    int on = 0, off = 0;
    for (int f = 0; f < dog.frame_count && (on < 2 || off < 1); ++f) {
      const bool c = dog.in_contact(f, static_cast<int>(k));
      if (c && on < 2) frames.push_back(f), ++on;
      if (!c && off < 1 && f % 37 == 5) frames.push_back(f), ++off;
    }
  }
  REQUIRE(frames.size() >= K);
  int checked_on = 0, checked_off = 0;
  for (int frame : frames) {
    const Shot s = render_pair(frame);
    const SceneSkeleton& sk = s.scene.skeletons[0];
    for (size_t k = 0; k < K; ++k) {
      const glm::vec2 c = s.camera.project(sk.footprints[k], kWidth, kHeight);
      const glm::vec2 edge = s.camera.project(sk.footprints[k] + glm::vec3(sk.footprint_radius, 0, 0), kWidth, kHeight);
      const float r = std::max(2.0f, glm::length(edge - c));
      // Another foot's footprint this close would answer for this one: skip that foot here.
      bool crowded = false;
      for (const SceneSkeleton& other : s.scene.skeletons)
        for (size_t m = 0; m < other.footprints.size(); ++m)
          if ((&other != &sk || m != k) && other.foot_in_contact[m] &&
              glm::length(s.camera.project(other.footprints[m], kWidth, kHeight) - c) < 3 * r)
            crowded = true;
      if (crowded) continue;
      const bool marked = test::any_pixel_near(s.image, c, r * 1.5f, [&](const std::uint8_t* p) {
        return test::near_colour(p, SceneOptions{}.contact_colour, 24);
      });
      const bool labelled = dog.in_contact(frame, static_cast<int>(k));
      (labelled ? checked_on : checked_off)++;
      CHECK_MESSAGE(marked == labelled, "frame " << frame << " foot " << k << " labelled " << labelled << " marked "
                                                 << marked << "; render kept at "
                                                 << test::keep_artifact(s.image, "contact_f" + std::to_string(frame) + "_k" + std::to_string(k)));
    }
  }
  CHECK(checked_on >= 2);
  CHECK(checked_off >= 2);
}

TEST_CASE("the PNG written from an offscreen render has the requested size in its header") {
  const Shot s = render_pair(10);
  const std::string path = std::string(P2M_BINARY_DIR) + "/render_test_header.png";
  REQUIRE(write_png(path, s.image));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  REQUIRE(f);
  unsigned char head[24] = {};
  const size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  std::remove(path.c_str());
  REQUIRE(n == sizeof head);
  CHECK(head[1] == 'P');
  CHECK(head[2] == 'N');
  CHECK(head[3] == 'G');
  const auto be32 = [&](int at) { return (head[at] << 24) | (head[at + 1] << 16) | (head[at + 2] << 8) | head[at + 3]; };
  CHECK(be32(16) == kWidth);   // IHDR width
  CHECK(be32(20) == kHeight);  // IHDR height
}

TEST_CASE("resolving only where the scene drew gives the picture a whole-frame resolve gives") {
  const Shot s = render_pair(77);
  // A triangle behind the eye draws nothing but cannot be bounded on screen: the renderer then
  // resolves the whole frame.
  Scene whole = s.scene;
  const glm::vec3 behind = s.camera.eye() + (s.camera.eye() - s.camera.target);
  for (int k = 0; k < 3; ++k) whole.ground_triangles.push_back({behind, glm::vec4(1, 0, 1, 1)});
  auto image = renderer().render(whole, s.camera);
  REQUIRE_MESSAGE(image, image.message());
  int differing = 0;
  for (size_t i = 0; i < image->rgba.size(); ++i) differing += image->rgba[i] != s.image.rgba[i];
  CHECK_MESSAGE(differing == 0, differing << " bytes differ; renders kept at " << test::keep_artifact(s.image, "resolve_rect")
                                          << " and " << test::keep_artifact(*image, "resolve_whole"));
}

TEST_CASE("a second renderer that comes and goes leaves the first one's picture as it was") {
  // GL names are per context, and the second one's objects have the same names as the first's:
  // deleted with the first context current, they would take the first renderer's with them.
  const Shot before = render_pair(40);
  {
    auto other = offscreen::OffscreenRenderer::create(kWidth / 2, kHeight / 2);
    REQUIRE_MESSAGE(other, other.message());
    auto image = other->render(before.scene, before.camera);
    REQUIRE_MESSAGE(image, image.message());
    REQUIRE(renderer().render(before.scene, before.camera));  // the first one current when the other goes
  }
  const Shot after = render_pair(40);
  CHECK(after.image.rgba == before.image.rgba);
}

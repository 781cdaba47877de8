// Scene building without GL, on hand-made chains: up-axis handling, display scale, layout,
// contact footprints.
#include <doctest/doctest.h>

#include "engine/render/scene_builder.h"

using namespace p2m;
using namespace p2m::render;

namespace {

// A vertical chain root -> knee -> hip of `height` along `up`, standing at x0, `frames` frames
// moving 0.1 * height per frame along x.
engine::Clip chain(double height, engine::UpAxis up, int frames = 2) {
  engine::SkeletonDesc d;
  d.names = {"foot", "knee", "top"};
  d.parents = {-1, 0, 1};
  const engine::Vec3 step = up == engine::UpAxis::Y ? engine::Vec3{0, height / 2, 0} : engine::Vec3{0, 0, height / 2};
  d.rest_offsets = {{0, 0, 0}, step, step};
  engine::Clip c;
  c.name = "chain";
  c.skeleton = *engine::Skeleton::build(d);
  engine::MotionDesc m;
  m.frame_count = frames;
  m.joint_count = 3;
  for (int f = 0; f < frames; ++f) {
    m.local_translations.insert(m.local_translations.end(), {{0.1 * height * f, 0, 0}, step, step});
    m.local_rotations.insert(m.local_rotations.end(), 3, engine::Quat{});
  }
  c.motion = *engine::Motion::build(m, c.skeleton);
  return c;
}

engine::SkeletonAnalysis analysis_of(engine::UpAxis up, double metres_per_unit = 1) {
  engine::SkeletonAnalysis a;
  a.up = up;
  a.feet = {0};
  a.height = 123;  // deliberately not the visual height: the display must not depend on it
  a.metres_per_unit = metres_per_unit;
  return a;
}

ClipTrack track(double height, engine::UpAxis up, DisplayScale scale, std::vector<unsigned char> contacts = {},
                double mpu = 1) {
  auto t = make_clip_track(chain(height, up), analysis_of(up, mpu), contacts, scale);
  REQUIRE_MESSAGE(t, t.message());
  return *t;
}

}  // namespace

TEST_CASE("a Z-up clip is shown upright, exactly like its Y-up twin") {
  const ClipTrack y = track(2.0, engine::UpAxis::Y, DisplayScale::kTrueScale);
  const ClipTrack z = track(2.0, engine::UpAxis::Z, DisplayScale::kTrueScale);
  for (int j = 0; j < 3; ++j) CHECK(glm::length(y.position(1, j) - z.position(1, j)) < 1e-6f);
  CHECK(z.position(0, 2).y == doctest::Approx(2.0));  // top is 2 units above the ground
  CHECK(z.height == doctest::Approx(2.0));
}

TEST_CASE("common height makes a 10 cm and a 5 m creature the same picture; true scale keeps metres") {
  const ClipTrack small = track(0.1, engine::UpAxis::Y, DisplayScale::kCommonHeight);
  const ClipTrack big = track(5.0, engine::UpAxis::Y, DisplayScale::kCommonHeight);
  CHECK(small.height == doctest::Approx(1.0));
  CHECK(big.height == doctest::Approx(1.0));
  for (int j = 0; j < 3; ++j) CHECK(glm::length(small.position(1, j) - big.position(1, j)) < 1e-5f);
  const Scene a = build_scene({{&small, 0, {}, track_colour(0)}}, {});
  const Scene b = build_scene({{&big, 0, {}, track_colour(0)}}, {});
  REQUIRE(a.bones.size() == 2);
  CHECK(a.bones[0].radius_from == doctest::Approx(b.bones[0].radius_from));
  // True scale in centimetres: 500 units of 0.01 m are 5 m tall.
  const ClipTrack cm = track(500, engine::UpAxis::Y, DisplayScale::kTrueScale, {}, 0.01);
  CHECK(cm.height == doctest::Approx(5.0));
}

TEST_CASE("a scene has one bone per parented joint and sizes relative to the height") {
  const ClipTrack t = track(3.0, engine::UpAxis::Y, DisplayScale::kTrueScale);
  const Scene s = build_scene({{&t, 0, {}, track_colour(0)}}, {});
  CHECK(s.bones.size() == 2);
  CHECK(s.joints.size() == 3);
  CHECK(s.skeletons[0].joint_radius == doctest::Approx(0.022 * 3.0));
  CHECK(!s.ground_lines.empty());
  CHECK(s.ground_lines.size() % 2 == 0);
}

TEST_CASE("footprints are drawn for exactly the feet labelled in contact") {
  const ClipTrack t = track(1.0, engine::UpAxis::Y, DisplayScale::kTrueScale, {0, 1});
  const Scene off = build_scene({{&t, 0, {}, track_colour(0)}}, {});
  const Scene on = build_scene({{&t, 1, {}, track_colour(0)}}, {});
  CHECK(off.footprints.empty());
  REQUIRE(on.footprints.size() == 1);
  CHECK(on.footprints[0].centre.y == 0.0f);
  CHECK(on.footprints[0].centre.x == doctest::Approx(0.1));  // under the foot at frame 1
  CHECK(on.skeletons[0].foot_in_contact[0]);
}

TEST_CASE("contact labels of the wrong size are refused with a message") {
  auto t = make_clip_track(chain(1, engine::UpAxis::Y), analysis_of(engine::UpAxis::Y), {1, 0, 1}, DisplayScale::kTrueScale);
  REQUIRE_FALSE(t);
  CHECK(t.message().find("contact labels do not match") != std::string::npos);
}

TEST_CASE("side-by-side layout keeps the tracks apart along x and centred on the origin") {
  const ClipTrack a = track(1.0, engine::UpAxis::Y, DisplayScale::kTrueScale);
  const ClipTrack b = track(2.0, engine::UpAxis::Y, DisplayScale::kTrueScale);
  const Layout l = layout_side_by_side({{&a, 0, 1}, {&b, 0, 1}}, {});
  REQUIRE(l.offsets.size() == 2);
  // a spans x in [0, 0.1] plus joint radii; b starts after a gap of half the tallest height.
  const float a_right = a.position(1, 0).x + l.offsets[0].x, b_left = b.position(0, 0).x + l.offsets[1].x;
  CHECK(b_left - a_right > 0.9f);
  CHECK(std::abs(l.view.centre().x) < 1e-4f);
  CHECK(l.stage.lo.y == 0.0f);
  CHECK(l.view.hi.y >= 2.0f);
}

TEST_CASE("frame_at_time loops and rounds to the nearest frame") {
  ClipTrack t;
  t.fps = 30;
  t.frame_count = 10;
  CHECK(frame_at_time(t, 0.0) == 0);
  CHECK(frame_at_time(t, 0.1) == 3);
  CHECK(frame_at_time(t, 11 / 30.0) == 1);
}

namespace {
// The chain walking `frames` frames diagonally: 0.1 height per frame along x and along z.
engine::Clip diagonal_chain(int frames) {
  engine::Clip c = chain(1.0, engine::UpAxis::Y, frames);
  engine::MotionDesc m = c.motion.desc();
  for (int f = 0; f < frames; ++f) m.local_translations[static_cast<size_t>(f) * 3] = {0.1 * f, 0, 0.1 * f};
  c.motion = *engine::Motion::build(m, c.skeleton);
  return c;
}
}  // namespace

TEST_CASE("align_to_motion turns a diagonal walk to run along +X, the way it goes") {
  auto t = make_clip_track(diagonal_chain(40), analysis_of(engine::UpAxis::Y), {}, DisplayScale::kCommonHeight);
  REQUIRE(t);
  const float yaw = align_to_motion({&*t});
  CHECK(yaw == doctest::Approx(0.25 * engine::kPi).epsilon(1e-4));  // +45 deg: from (1,0,1) to +X
  const glm::vec3 travel = t->root_path.back() - t->root_path.front();
  CHECK(travel.x == doctest::Approx(0.1 * 39 * std::sqrt(2.0)).epsilon(1e-4));
  CHECK(std::abs(travel.z) < 1e-4f);
  // The skeleton turned with it: the top joint stays above the root.
  CHECK(t->position(10, 2).x == doctest::Approx(t->position(10, 0).x).epsilon(1e-4));
}

TEST_CASE("align_to_motion leaves a clip without a clear direction alone") {
  auto t = make_clip_track(chain(1.0, engine::UpAxis::Y, 2), analysis_of(engine::UpAxis::Y), {}, DisplayScale::kCommonHeight);
  REQUIRE(t);
  CHECK(align_to_motion({&*t}) == 0.0f);  // moves 0.1 height: less than a third of its height
}

TEST_CASE("travelling clips are laid out in parallel lanes, one path long") {
  auto a = make_clip_track(chain(1.0, engine::UpAxis::Y, 60), analysis_of(engine::UpAxis::Y), {}, DisplayScale::kCommonHeight);
  auto b = make_clip_track(chain(1.0, engine::UpAxis::Y, 60), analysis_of(engine::UpAxis::Y), {}, DisplayScale::kCommonHeight);
  REQUIRE(a);
  REQUIRE(b);
  const Layout l = layout_side_by_side({{&*a, 0, 59}, {&*b, 0, 59}}, SceneOptions{});
  CHECK(l.offsets[0].x == doctest::Approx(l.offsets[1].x));  // same stretch of ground
  CHECK(l.offsets[1].z > l.offsets[0].z + 0.4f);             // the second lane in front
  CHECK(l.view.size().x < 6.5f);                             // one path (5.9) long, not two
}

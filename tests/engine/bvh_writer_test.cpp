// BVH writer: BVH -> BVH -> BVH round trips of every real file, channel-less (glTF-like)
// skeletons, partial channel layouts, gimbal lock, names, and the atomic file write.
#include "engine/bvh_writer.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/bvh_reader.h"
#include "engine/gltf_reader.h"
#include "engine/kinematics.h"
#include "tests/test_paths.h"

using namespace p2m::engine;

namespace {

std::vector<std::string> shared_bvh_files() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(p2m::test::shared_data("")))
    if (e.path().extension() == ".bvh") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Bounding-box diagonal of frame 0, the "height" the tolerances are relative to.
double frame0_extent(const Skeleton& sk, const Motion& m) {
  const WorldPose p = world_pose(sk, m, 0);
  Vec3 lo = p.positions[0], hi = lo;
  for (const Vec3& v : p.positions)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  return length(hi - lo);
}

// Largest world-position gap between two clips, joints matched by name.
double worst_gap(const Skeleton& sa, const Motion& ma, const Skeleton& sb, const Motion& mb) {
  REQUIRE(ma.frame_count() == mb.frame_count());
  const auto pa = clip_world_positions(sa, ma), pb = clip_world_positions(sb, mb);
  std::vector<int> map;
  for (int j = 0; j < sa.joint_count(); ++j) {
    map.push_back(sb.find(sa.name(j)));
    REQUIRE_MESSAGE(map.back() >= 0, sa.name(j));
  }
  double worst = 0;
  const size_t na = sa.joint_count(), nb = sb.joint_count();
  for (size_t f = 0; f < static_cast<size_t>(ma.frame_count()); ++f)
    for (size_t j = 0; j < na; ++j) worst = std::max(worst, length(pa[f * na + j] - pb[f * nb + map[j]]));
  return worst;
}

Clip reparse(const Skeleton& sk, const Motion& m, const std::string& name) {
  auto r = parse_bvh(write_bvh_string(sk, m), name);
  REQUIRE_MESSAGE(r, r.message());
  return std::move(*r);
}

// A glTF-like skeleton: no channels, no End Sites, a leaf JOINT, a translating non-root joint.
struct GltfLike {
  Skeleton sk;
  Motion mo;
};
GltfLike gltf_like() {
  SkeletonDesc d;
  d.names = {"root", "spine", "head", "arm", "hand"};
  d.parents = {-1, 0, 1, 1, 3};
  d.rest_offsets = {{0, 1, 0}, {0, 0.5, 0}, {0, 0.4, 0.1}, {0.3, 0.2, 0}, {0.25, 0, 0}};
  d.rest_rotations = {Quat{}, axis_angle({1, 0, 0}, 0.3), Quat{}, Quat{}, Quat{}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  MotionDesc m;
  m.frame_count = 4;
  m.joint_count = 5;
  m.frame_time_s = 1.0 / 24;
  for (int f = 0; f < 4; ++f)
    for (int j = 0; j < 5; ++j) {
      Vec3 t = d.rest_offsets[j];
      if (j == 0) t = t + Vec3{0.1 * f, 0, -0.05 * f};
      if (j == 3) t.x += 0.02 * f;  // a sliding shoulder
      m.local_translations.push_back(t);
      m.local_rotations.push_back(normalize(axis_angle(normalize(Vec3{1.0 + j, 2.0 - f, 0.5}), 0.2 * f + 0.1 * j)));
    }
  auto mo = Motion::build(m, *sk);
  REQUIRE(mo);
  return {std::move(*sk), std::move(*mo)};
}

}  // namespace

TEST_CASE("BVH -> BVH -> BVH keeps hierarchy, channels, names and world positions of every shared file") {
  const auto files = shared_bvh_files();
  REQUIRE(files.size() >= 20);
  for (const auto& path : files) {
    INFO(path);
    auto a = read_bvh_file(path);
    REQUIRE_MESSAGE(a, a.message());
    const Clip b = reparse(a->skeleton, a->motion, "b.bvh");
    const Clip c = reparse(b.skeleton, b.motion, "c.bvh");
    for (const Clip* x : {&b, &c}) {
      CHECK(x->skeleton.names() == a->skeleton.names());
      CHECK(x->skeleton.parents() == a->skeleton.parents());
      CHECK(x->skeleton.desc().channels == a->skeleton.desc().channels);
      CHECK(x->skeleton.desc().end_site == a->skeleton.desc().end_site);
      CHECK(x->motion.frame_count() == a->motion.frame_count());
      CHECK(x->motion.frame_time_s() == a->motion.frame_time_s());
    }
    const double height = frame0_extent(a->skeleton, a->motion);
    REQUIRE(height > 0);
    CHECK(worst_gap(a->skeleton, a->motion, b.skeleton, b.motion) < 1e-5 * height);
    CHECK(worst_gap(a->skeleton, a->motion, c.skeleton, c.motion) < 1e-5 * height);
  }
}

TEST_CASE("every glTF animation in shared/data keeps its joints and world positions through BVH") {
  int clips = 0;
  for (const char* file : {"gltf/Fox.glb", "gltf/CesiumMan.glb", "gltf/BrainStem.glb"}) {
    auto asset = read_gltf_file(p2m::test::shared_data(file));
    REQUIRE_MESSAGE(asset, asset.message());
    for (const Clip& a : asset->animations) {
      INFO(file << " " << a.name);
      ++clips;
      const Clip b = reparse(asset->skeleton, a.motion, "b.bvh");
      CHECK(b.skeleton.joint_count() == asset->skeleton.joint_count());
      CHECK(b.skeleton.names() == asset->skeleton.names());
      const double height = frame0_extent(asset->skeleton, a.motion);
      CHECK(worst_gap(asset->skeleton, a.motion, b.skeleton, b.motion) < 1e-5 * height);
    }
  }
  CHECK(clips >= 5);
}

TEST_CASE("a channel-less skeleton gets ZXY rotations, root positions, and positions where it moves") {
  const GltfLike g = gltf_like();
  const Clip b = reparse(g.sk, g.mo, "b.bvh");
  using C = Channel;
  const std::vector<C> pos_zxy = {C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation};
  const std::vector<C> zxy = {C::Zrotation, C::Xrotation, C::Yrotation};
  CHECK(b.skeleton.channels(0) == pos_zxy);
  CHECK(b.skeleton.channels(1) == zxy);
  CHECK(b.skeleton.channels(3) == pos_zxy);  // the sliding shoulder
  CHECK(b.skeleton.channels(4) == zxy);
}

TEST_CASE("leaves that are not End Sites read back as joints with the same names and count") {
  const GltfLike g = gltf_like();
  const std::string text = write_bvh_string(g.sk, g.mo);
  CHECK(text.find("End Site") == std::string::npos);
  const Clip b = reparse(g.sk, g.mo, "b.bvh");
  CHECK(b.skeleton.names() == g.sk.names());
  CHECK(b.skeleton.parents() == g.sk.parents());
  CHECK_FALSE(b.skeleton.is_end_site(2));
  CHECK(b.skeleton.is_leaf(2));
}

TEST_CASE("a channel-less skeleton keeps its world positions through BVH") {
  const GltfLike g = gltf_like();
  const Clip b = reparse(g.sk, g.mo, "b.bvh");
  CHECK(worst_gap(g.sk, g.mo, b.skeleton, b.motion) < 1e-8);
}

TEST_CASE("partial channel triples are completed, present channels first, and keep the motion") {
  // Root: all positions and Yrotation only; Arm: Xrotation Zrotation only.
  SkeletonDesc d;
  d.names = {"hips", "arm", "arm_End"};
  d.parents = {-1, 0, 1};
  d.rest_offsets = {{0, 0, 0}, {0, 10, 0}, {0, 0, 5}};
  using C = Channel;
  d.channels = {{C::Xposition, C::Yposition, C::Zposition, C::Yrotation}, {C::Xrotation, C::Zrotation}, {}};
  d.end_site = {false, false, true};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  MotionDesc m;
  m.frame_count = 3;
  m.joint_count = 3;
  for (int f = 0; f < 3; ++f) {
    m.local_translations.insert(m.local_translations.end(), {{1.0 * f, 2, 3}, {0, 10, 0}, {0, 0, 5}});
    m.local_rotations.insert(m.local_rotations.end(),
                             {axis_angle({0, 1, 0}, 0.4 * f),
                              axis_angle({1, 0, 0}, 0.3 * f + 0.1) * axis_angle({0, 0, 1}, -0.2 * f), Quat{}});
  }
  auto mo = Motion::build(m, *sk);
  REQUIRE(mo);
  const Clip b = reparse(*sk, *mo, "b.bvh");
  CHECK(b.skeleton.channels(0) ==
        std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Yrotation, C::Xrotation, C::Zrotation});
  CHECK(b.skeleton.channels(1) == std::vector<C>{C::Xrotation, C::Zrotation, C::Yrotation});
  CHECK(worst_gap(*sk, *mo, b.skeleton, b.motion) < 1e-8);
}

TEST_CASE("a lone position channel is completed to x, y, z") {
  SkeletonDesc d;
  d.names = {"hips", "tail"};
  d.parents = {-1, 0};
  d.rest_offsets = {{0, 0, 0}, {1, 2, 3}};
  using C = Channel;
  d.channels = {{C::Zrotation, C::Xrotation, C::Yrotation}, {C::Yposition}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  MotionDesc m;
  m.frame_count = 2;
  m.joint_count = 2;
  m.local_translations = {{0, 0, 0}, {1, 2, 3}, {0, 0, 0}, {1, 7, 3}};
  m.local_rotations = {Quat{}, Quat{}, axis_angle({0, 0, 1}, 0.5), Quat{}};
  auto mo = Motion::build(m, *sk);
  REQUIRE(mo);
  const Clip b = reparse(*sk, *mo, "b.bvh");
  CHECK(b.skeleton.channels(1) == std::vector<C>{C::Yposition, C::Xposition, C::Zposition});
  CHECK(worst_gap(*sk, *mo, b.skeleton, b.motion) < 1e-8);
}

TEST_CASE("channels are added where the motion moves or turns a joint that has none for it") {
  SkeletonDesc d;
  d.names = {"hips", "arm"};
  d.parents = {-1, 0};
  d.rest_offsets = {{0, 0, 0}, {0, 10, 0}};
  using C = Channel;
  d.channels = {{C::Zrotation, C::Xrotation, C::Yrotation}, {C::Xposition, C::Yposition, C::Zposition}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  MotionDesc m;
  m.frame_count = 2;
  m.joint_count = 2;
  // Frame 1 moves the root (no position channels) and turns the arm (no rotation channels).
  m.local_translations = {{0, 0, 0}, {0, 10, 0}, {0, 0.5, 0}, {0, 10, 0}};
  m.local_rotations = {Quat{}, Quat{}, axis_angle({0, 0, 1}, 0.5), axis_angle({1, 0, 0}, 0.7)};
  auto mo = Motion::build(m, *sk);
  REQUIRE(mo);
  const Clip b = reparse(*sk, *mo, "b.bvh");
  CHECK(b.skeleton.channels(0) ==
        std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation});
  CHECK(b.skeleton.channels(1) ==
        std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation});
  CHECK(worst_gap(*sk, *mo, b.skeleton, b.motion) < 1e-8);
}

TEST_CASE("rotations at gimbal lock round-trip the world positions") {
  SkeletonDesc d;
  d.names = {"root", "a", "b", "c"};
  d.parents = {-1, 0, 1, 2};
  d.rest_offsets = {{0, 0, 0}, {0, 50, 0}, {0, 0, 50}, {50, 0, 0}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  MotionDesc m;
  m.frame_count = 5;
  m.joint_count = 4;
  // Pitch about X of exactly 90 degrees and a hair off it: the middle angle of ZXY.
  const double pitch[5] = {kPi / 2, kPi / 2 - 1e-9, kPi / 2 + 1e-7, -kPi / 2, kPi / 2 - 1e-4};
  for (int f = 0; f < 5; ++f)
    for (int j = 0; j < 4; ++j) {
      m.local_translations.push_back(d.rest_offsets[j]);
      m.local_rotations.push_back(axis_angle({0, 0, 1}, 0.3 * j + 0.1 * f) * axis_angle({1, 0, 0}, pitch[f]) *
                                  axis_angle({0, 1, 0}, 0.7 - 0.2 * j));
    }
  auto mo = Motion::build(m, *sk);
  REQUIRE(mo);
  const Clip b = reparse(*sk, *mo, "b.bvh");
  CHECK(worst_gap(*sk, *mo, b.skeleton, b.motion) < 1e-5 * 150 * 1e-2);
}

TEST_CASE("names that would break the file are made safe and unique") {
  SkeletonDesc d;
  d.names = {"root", "arm{", "a\nb", "a_b", "  "};
  d.parents = {-1, 0, 0, 0, 0};
  d.rest_offsets = {{}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
  auto sk = Skeleton::build(d);
  REQUIRE(sk);
  const Motion mo = Motion::rest_pose(*sk);
  const Clip b = reparse(*sk, mo, "b.bvh");
  CHECK(b.skeleton.names() == std::vector<std::string>{"root", "arm_", "a_b", "a_b_3", "joint_4"});
}

TEST_CASE("write_bvh_file writes a readable file and leaves no temporary behind") {
  const auto dir = std::filesystem::temp_directory_path() / ("p2m_bvh_writer_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const GltfLike g = gltf_like();
  const std::string path = (dir / "out.bvh").string();
  {
    std::ofstream old(path);
    old << "an older file that must be replaced whole";
  }
  REQUIRE(write_bvh_file(path, g.sk, g.mo));
  auto r = read_bvh_file(path);
  REQUIRE_MESSAGE(r, r.message());
  CHECK(r->skeleton.joint_count() == 5);
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.is_regular_file();
  CHECK(entries == 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("write_bvh_file reports an unwritable path and creates nothing") {
  const GltfLike g = gltf_like();
  const p2m::Status s = write_bvh_file("/nonexistent_p2m_dir/out.bvh", g.sk, g.mo);
  REQUIRE_FALSE(s);
  CHECK(s.message().find("/nonexistent_p2m_dir/out.bvh: cannot create a temporary file") == 0);
  CHECK_FALSE(std::filesystem::exists("/nonexistent_p2m_dir"));
}

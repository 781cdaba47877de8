// glTF export: our reader reads every export back to the motion that was written (world joint
// positions within 1e-5 of the skeleton's size), the asset's meshes, skins, materials and images
// come out unchanged, the file obeys the channel rules we promise, and bad requests fail cleanly.
// Same macros as engine/tinygltf_impl.cpp: they change tinygltf's class defaults.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/analysis.h"
#include "engine/clip_io.h"
#include "engine/gltf_reader.h"
#include "engine/gltf_writer.h"
#include "engine/kinematics.h"
#include "tests/test_paths.h"

using namespace p2m::engine;
using p2m::Status;
using p2m::test::shared_data;
namespace fs = std::filesystem;

namespace {

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "p2m_gltf_export_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

double size_of(const Skeleton& sk) {
  const WorldPose rest = world_pose(sk, Motion::rest_pose(sk), 0);
  Vec3 lo = rest.positions[0], hi = lo;
  for (const Vec3& p : rest.positions)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  return length(hi - lo);
}

// A motion no file holds: every joint swings about its own axis with its own phase, and the root
// travels and turns, so a wrong parent frame, hemisphere or translation rule shows in world space.
Clip swinging_clip(const Skeleton& sk, const std::string& name, int frames = 40) {
  MotionDesc d;
  d.frame_time_s = 1.0 / 30.0;
  d.frame_count = frames;
  d.joint_count = sk.joint_count();
  const double size = size_of(sk);
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < sk.joint_count(); ++j) {
      const Vec3 axis = normalize(Vec3{std::sin(j * 1.3), std::cos(j * 0.7), 0.5});
      // Up to 3.5 rad at the root: its quaternion crosses hemispheres within the clip.
      const double angle = j == 0 ? 3.5 * f / frames : 0.6 * std::sin(0.25 * f + j);
      d.local_rotations.push_back(normalize(sk.rest_rotation(j) * axis_angle(axis, angle)));
      Vec3 t = sk.rest_offset(j);
      if (j == 0) t += Vec3{0.02 * size * f, 0.01 * size * std::sin(0.3 * f), -0.01 * size * f};
      d.local_translations.push_back(t);
    }
  auto m = Motion::build(std::move(d), sk, name);
  REQUIRE(m);
  return Clip{"test", name, sk, std::move(*m)};
}

const Clip& find_animation(const GltfAsset& asset, const std::string& name) {
  for (const Clip& c : asset.animations)
    if (c.name == name) return c;
  FAIL("no animation named " << name);
  return asset.animations.front();
}

// Largest distance of a joint between the two clips' world poses, over all frames.
double world_gap(const Clip& a, const Clip& b) {
  REQUIRE(a.motion.frame_count() == b.motion.frame_count());
  REQUIRE(a.skeleton.joint_count() == b.skeleton.joint_count());
  const auto pa = clip_world_positions(a.skeleton, a.motion), pb = clip_world_positions(b.skeleton, b.motion);
  double worst = 0;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, length(pa[i] - pb[i]));
  return worst;
}

tinygltf::Model raw(const std::string& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                           void*) { return true; },
                        nullptr);
  tinygltf::Model m;
  std::string err, warn;
  REQUIRE_MESSAGE(loader.LoadBinaryFromFile(&m, &err, &warn, path), err);
  return m;
}

// The bytes of an accessor as floats (tightly packed FLOAT data only: what we write).
std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[size_t(accessor)];
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& v = m.bufferViews[size_t(a.bufferView)];
  const size_t n = a.count * size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
  std::vector<float> out(n);
  std::memcpy(out.data(), m.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset, n * 4);
  return out;
}

std::vector<unsigned char> view_bytes(const tinygltf::Model& m, int view) {
  const tinygltf::BufferView& v = m.bufferViews[size_t(view)];
  const auto* p = m.buffers[size_t(v.buffer)].data.data() + v.byteOffset;
  return {p, p + v.byteLength};
}

void check_round_trip_on_asset(const std::string& asset_name) {
  const std::string in = shared_data("gltf/" + asset_name);
  auto asset = read_gltf_file(in);
  REQUIRE(asset);
  const Clip clip = swinging_clip(asset->skeleton, "p2m swing");
  const std::string out = temp_path(asset_name);
  SaveOptions so;
  so.target_asset = in;
  REQUIRE_MESSAGE(save_clip(out, clip, so), save_clip(out, clip, so).message());
  GltfReadOptions ro;
  ro.sample_fps = clip.motion.fps();
  auto back = read_gltf_file(out, ro);
  REQUIRE_MESSAGE(back, back.message());
  CHECK(back->skeleton.names() == asset->skeleton.names());
  const double gap = world_gap(clip, find_animation(*back, "p2m swing"));
  CHECK_MESSAGE(gap <= 1e-5 * size_of(clip.skeleton), asset_name << ": gap " << gap << " of size " << size_of(clip.skeleton));

  // Everything else is the asset's: same meshes, skins, materials, textures, image bytes, and its
  // own animations before ours.
  const tinygltf::Model a = raw(in), b = raw(out);
  CHECK(b.meshes.size() == a.meshes.size());
  CHECK(b.skins.size() == a.skins.size());
  CHECK(b.materials.size() == a.materials.size());
  CHECK(b.textures.size() == a.textures.size());
  CHECK(b.extensionsUsed == a.extensionsUsed);
  REQUIRE(b.images.size() == a.images.size());
  for (size_t i = 0; i < a.images.size(); ++i)
    CHECK(view_bytes(b, b.images[i].bufferView) == view_bytes(a, a.images[i].bufferView));
  for (size_t i = 0; i < a.accessors.size(); ++i) {  // the asset's data is untouched
    const auto& x = a.accessors[i];
    const auto& y = b.accessors[i];
    CHECK((x.count == y.count && x.type == y.type && x.componentType == y.componentType));
    if (x.bufferView >= 0 && x.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) CHECK(floats(a, int(i)) == floats(b, int(i)));
  }
  // The exported animation first (what viewers play), then the asset's own in their order.
  REQUIRE(b.animations.size() == a.animations.size() + 1);
  CHECK(b.animations.front().name == "p2m swing");
  for (size_t i = 0; i < a.animations.size(); ++i) CHECK(b.animations[i + 1].name == a.animations[i].name);
}

}  // namespace

TEST_CASE("Fox: the exported animation reads back to the same world motion, the asset otherwise unchanged") {
  check_round_trip_on_asset("Fox.glb");
}

TEST_CASE("CesiumMan: non-joint nodes above the skin (Z_UP, Armature) are undone in the node TRS") {
  check_round_trip_on_asset("CesiumMan.glb");
}

TEST_CASE("BrainStem: several skin roots (a synthetic root) and unnamed joints") { check_round_trip_on_asset("BrainStem.glb"); }

TEST_CASE("channels: LINEAR, shared input with min/max, unit quaternions in one hemisphere, translation only where it moves") {
  const std::string in = shared_data("gltf/Fox.glb");
  auto asset = read_gltf_file(in);
  REQUIRE(asset);
  const Clip clip = swinging_clip(asset->skeleton, "swing", 50);
  const std::string out = temp_path("channels.glb");
  SaveOptions so;
  so.target_asset = in;
  so.replace_animations = true;
  REQUIRE(save_clip(out, clip, so));
  const tinygltf::Model m = raw(out);
  REQUIRE(m.animations.size() == 1);  // replaced
  const tinygltf::Animation& anim = m.animations[0];
  int rotations = 0, translations = 0;
  for (const auto& ch : anim.channels) {
    const auto& s = anim.samplers[size_t(ch.sampler)];
    CHECK(s.interpolation == "LINEAR");
    const auto& input = m.accessors[size_t(s.input)];
    REQUIRE(input.minValues.size() == 1);
    CHECK(input.minValues[0] == 0);
    CHECK(input.maxValues[0] == doctest::Approx(49.0 / 30.0).epsilon(1e-6));
    const std::vector<float> v = floats(m, s.output);
    if (ch.target_path == "rotation") {
      ++rotations;
      for (size_t k = 0; k + 4 <= v.size(); k += 4) {
        CHECK(std::fabs(v[k] * v[k] + v[k + 1] * v[k + 1] + v[k + 2] * v[k + 2] + v[k + 3] * v[k + 3] - 1) < 1e-6);
        if (k >= 4) CHECK(v[k] * v[k - 4] + v[k + 1] * v[k - 3] + v[k + 2] * v[k - 2] + v[k + 3] * v[k - 1] >= 0);
      }
    } else {
      CHECK(ch.target_path == "translation");
      ++translations;
      CHECK(ch.target_node == asset->joint_nodes[0]);  // only the root travels
    }
  }
  CHECK(rotations == asset->skeleton.joint_count());
  CHECK(translations == 1);

  // The replaced animations' data went with them: every accessor left is used by the mesh, the
  // skin or our animation, and the mesh data is the asset's.
  std::vector<int> refs;
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      refs.push_back(p.indices);
      for (const auto& [name, a] : p.attributes) refs.push_back(a);
    }
  for (const auto& skin : m.skins) refs.push_back(skin.inverseBindMatrices);
  for (const auto& smp : anim.samplers) refs.insert(refs.end(), {smp.input, smp.output});
  for (size_t i = 0; i < m.accessors.size(); ++i) CHECK(std::count(refs.begin(), refs.end(), int(i)) > 0);
  const tinygltf::Model a = raw(in);
  const auto& pa = a.meshes[0].primitives[0];
  const auto& pb = m.meshes[0].primitives[0];
  CHECK(floats(a, pa.attributes.at("POSITION")) == floats(m, pb.attributes.at("POSITION")));
  CHECK(view_bytes(a, a.images[0].bufferView) == view_bytes(m, m.images[0].bufferView));
}

TEST_CASE("BVH target: a proxy character whose skin reads back as the BVH skeleton with the same motion") {
  auto clip = load_clip(shared_data("dog/D1_010_KAN01_002.bvh"));
  REQUIRE(clip);
  const std::string out = temp_path("dog.glb");
  REQUIRE(save_clip(out, *clip));
  GltfReadOptions ro;
  ro.sample_fps = clip->motion.fps();
  auto back = read_gltf_file(out, ro);
  REQUIRE_MESSAGE(back, back.message());
  CHECK(back->skeleton.names() == clip->skeleton.names());
  CHECK(back->skeleton.parents() == clip->skeleton.parents());
  REQUIRE(back->animations.size() == 1);
  CHECK(back->animations[0].name == clip->name);
  const double gap = world_gap(*clip, back->animations[0]);
  CHECK_MESSAGE(gap <= 1e-5 * size_of(clip->skeleton), "gap " << gap);

  // The mesh: 8 flat triangles per bone of non-zero length, each vertex on its bone's parent joint
  // with weight 1, and at rest it lies between the bone's two joints.
  const tinygltf::Model m = raw(out);
  REQUIRE(m.meshes.size() == 1);
  const auto& prim = m.meshes[0].primitives[0];
  const std::vector<float> pos = floats(m, prim.attributes.at("POSITION"));
  const std::vector<float> w = floats(m, prim.attributes.at("WEIGHTS_0"));
  const Skeleton& sk = clip->skeleton;
  const WorldPose rest = world_pose(sk, Motion::rest_pose(sk), 0);
  int bones = 0;
  for (int j = 1; j < sk.joint_count(); ++j) bones += length(sk.rest_offset(j)) > 1e-4 * size_of(sk);
  CHECK(pos.size() == size_t(bones) * 24 * 3);
  for (size_t k = 0; k < w.size(); k += 4) CHECK((w[k] == 1 && w[k + 1] == 0 && w[k + 2] == 0 && w[k + 3] == 0));
  const auto& ja = m.accessors[size_t(prim.attributes.at("JOINTS_0"))];
  REQUIRE(ja.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
  const std::vector<unsigned char> joints = view_bytes(m, ja.bufferView);
  for (size_t v = 0; v < pos.size() / 3; ++v) {
    const Vec3 p{pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]};
    const Vec3 a = rest.positions[joints[v * 4]];
    double nearest_child = 1e30;  // some child of that joint ends the bone the vertex belongs to
    for (int c : sk.children(joints[v * 4])) {
      const Vec3 b = rest.positions[size_t(c)];
      const double along = dot(p - a, normalize(b - a)), off = length(p - a - normalize(b - a) * along);
      if (along >= -1e-4 && along <= length(b - a) * 1.0001 && off <= 0.1001 * length(b - a)) nearest_child = 0;
    }
    CHECK(nearest_child == 0);
  }
}

TEST_CASE("root motion in place: the root keeps frame 0's ground position, its height moves") {
  auto clip = load_clip(shared_data("dog/D1_010_KAN01_002.bvh"));
  REQUIRE(clip);
  const Clip still = without_root_travel(*clip);
  const int up = up_index(analyze_skeleton(clip->skeleton, clip->motion).up);
  double height_change = 0;
  for (int f = 0; f < still.motion.frame_count(); ++f)
    for (int a = 0; a < 3; ++a) {
      if (a == up) height_change = std::max(height_change, std::fabs(still.motion.root_translation(f)[a] - clip->motion.root_translation(f)[a]));
      else CHECK(still.motion.root_translation(f)[a] == clip->motion.root_translation(0)[a]);
    }
  CHECK(height_change == 0);
  CHECK(length(clip->motion.root_translation(clip->motion.frame_count() - 1) - clip->motion.root_translation(0)) > 10);
}

TEST_CASE("bad requests: another skeleton's asset, a missing asset, an unwritable path, a wrong extension") {
  auto fox = read_gltf_file(shared_data("gltf/Fox.glb"));
  REQUIRE(fox);
  const Clip clip = swinging_clip(fox->skeleton, "x", 3);
  SaveOptions so;
  so.target_asset = shared_data("gltf/CesiumMan.glb");
  // A folder of its own: ctest runs the other export tests at the same time, and their temporary files
  // in the shared folder are not this test's to judge.
  const fs::path own = temp_path("bad_requests");
  fs::create_directories(own);
  const std::string out = (own / "bad.glb").string();
  fs::remove(out);
  Status s = save_clip(out, clip, so);
  CHECK(!s);
  CHECK(s.message().find("CesiumMan.glb") != std::string::npos);
  CHECK(s.message().find("differ from the clip's") != std::string::npos);
  CHECK(!fs::exists(out));

  so.target_asset = temp_path("no_such.glb");
  s = save_clip(out, clip, so);
  CHECK(!s);
  CHECK(s.message().find("no_such.glb") != std::string::npos);

  so.target_asset = shared_data("gltf/Fox.glb");
  const std::string nowhere = temp_path("no_dir") + "/x.glb";
  s = save_clip(nowhere, clip, so);
  CHECK(!s);
  CHECK(s.message().find(nowhere) == 0);
  CHECK(s.message().find('\n') == std::string::npos);

  s = save_clip((own / "x.fbx").string(), clip, so);
  CHECK(!s);
  CHECK(s.message().find("unsupported output type") != std::string::npos);
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    CHECK_MESSAGE(e.path().string().find(".tmp") == std::string::npos, e.path());
}

TEST_CASE("a .gltf with an external buffer and an external image becomes one self-contained file") {
  // The Fox as .gltf + fox.bin + texture.png, written by tinygltf itself.
  tinygltf::Model m = raw(shared_data("gltf/Fox.glb"));
  REQUIRE(m.images.size() == 1);
  const std::vector<unsigned char> texture = view_bytes(m, m.images[0].bufferView);
  const fs::path dir = fs::path(temp_path("external"));
  fs::create_directories(dir / "sub dir");
  {
    std::FILE* f = std::fopen((dir / "sub dir" / "tex ture.png").c_str(), "wb");
    REQUIRE(f);
    std::fwrite(texture.data(), 1, texture.size(), f);
    std::fclose(f);
  }
  m.images[0].bufferView = -1;
  m.images[0].uri = "sub%20dir/tex%20ture.png";
  m.buffers[0].uri = "fox.bin";
  tinygltf::TinyGLTF writer;
  const std::string in = (dir / "fox.gltf").string();
  REQUIRE(writer.WriteGltfSceneToFile(&m, in, false, false, true, false));
  REQUIRE(fs::exists(dir / "fox.bin"));

  auto asset = read_gltf_file(in);
  REQUIRE_MESSAGE(asset, asset.message());
  const Clip clip = swinging_clip(asset->skeleton, "swing", 5);
  SaveOptions so;
  so.target_asset = in;
  const std::string out = temp_path("from_external.glb");
  REQUIRE_MESSAGE(save_clip(out, clip, so), save_clip(out, clip, so).message());
  const tinygltf::Model b = raw(out);
  REQUIRE(b.buffers.size() == 1);
  CHECK(b.buffers[0].uri.empty());
  REQUIRE(b.images.size() == 1);
  CHECK(b.images[0].uri.empty());
  CHECK(b.images[0].mimeType == "image/png");
  CHECK(view_bytes(b, b.images[0].bufferView) == texture);
  GltfReadOptions ro;
  ro.sample_fps = 30;
  auto back = read_gltf_file(out, ro);
  REQUIRE(back);
  CHECK(world_gap(clip, find_animation(*back, "swing")) <= 1e-5 * size_of(clip.skeleton));

  // The image gone: one clear error naming it, no output.
  fs::remove(dir / "sub dir" / "tex ture.png");
  fs::remove(out);
  const Status s = save_clip(out, clip, so);
  CHECK(!s);
  CHECK(s.message().find("image 0 cannot be read") != std::string::npos);
  CHECK(!fs::exists(out));
}

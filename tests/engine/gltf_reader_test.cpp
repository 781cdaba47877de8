// glTF reader: real skins (Fox, CesiumMan, BrainStem) against world transforms computed here from
// tinygltf's raw node data, hand-computed resampling fixtures, and one bad fixture per failure.
// Same macros as engine/tinygltf_impl.cpp: they change tinygltf's class defaults.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "engine/analysis.h"
#include "engine/clip_io.h"
#include "engine/gltf_reader.h"
#include "engine/kinematics.h"
#include "tests/test_paths.h"

using namespace p2m::engine;
using p2m::test::fixture;
using p2m::test::shared_data;
using p2m::Result;

namespace {

// ---- An independent reference: full 4x4 node matrices (with scale) multiplied up the tree. ----
using Mat4 = std::array<double, 16>;  // column-major like glTF

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr)
      for (int k = 0; k < 4; ++k) r[c * 4 + rr] += a[k * 4 + rr] * b[c * 4 + k];
  return r;
}

struct NodeTrs {
  std::array<double, 3> t{0, 0, 0};
  std::array<double, 4> r{0, 0, 0, 1};  // x y z w
  std::array<double, 3> s{1, 1, 1};
};

Mat4 trs_matrix(const NodeTrs& n) {
  const double x = n.r[0], y = n.r[1], z = n.r[2], w = n.r[3];
  const double len = std::sqrt(x * x + y * y + z * z + w * w);
  const double qx = x / len, qy = y / len, qz = z / len, qw = w / len;
  const double rot[3][3] = {{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)},
                            {2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)},
                            {2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)}};
  Mat4 m{};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c * 4 + r] = rot[r][c] * n.s[c];
  m[12] = n.t[0], m[13] = n.t[1], m[14] = n.t[2], m[15] = 1;
  return m;
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

struct Reference {
  tinygltf::Model model;
  std::vector<int> parent;
  std::vector<NodeTrs> rest;  // only for nodes without a matrix
};

Reference load_reference(const std::string& path) {
  Reference ref;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&ref.model, &err, &warn, path));
  ref.parent.assign(ref.model.nodes.size(), -1);
  ref.rest.resize(ref.model.nodes.size());
  for (size_t i = 0; i < ref.model.nodes.size(); ++i) {
    const auto& n = ref.model.nodes[i];
    for (int c : n.children) ref.parent[static_cast<size_t>(c)] = static_cast<int>(i);
    if (n.translation.size() == 3) ref.rest[i].t = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.rotation.size() == 4) ref.rest[i].r = {n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]};
    if (n.scale.size() == 3) ref.rest[i].s = {n.scale[0], n.scale[1], n.scale[2]};
  }
  return ref;
}

Mat4 local_matrix(const Reference& ref, const std::vector<NodeTrs>& pose, int node) {
  const auto& n = ref.model.nodes[static_cast<size_t>(node)];
  if (n.matrix.size() == 16) {
    Mat4 m;
    for (int i = 0; i < 16; ++i) m[i] = n.matrix[static_cast<size_t>(i)];
    return m;
  }
  return trs_matrix(pose[static_cast<size_t>(node)]);
}

Vec3 world_position(const Reference& ref, const std::vector<NodeTrs>& pose, int node) {
  Mat4 m = local_matrix(ref, pose, node);
  for (int p = ref.parent[static_cast<size_t>(node)]; p >= 0; p = ref.parent[static_cast<size_t>(p)])
    m = mul(local_matrix(ref, pose, p), m);
  return {m[12], m[13], m[14]};
}

std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const auto& a = m.accessors[static_cast<size_t>(accessor)];
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const auto& bv = m.bufferViews[static_cast<size_t>(a.bufferView)];
  const size_t n = a.count * static_cast<size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)));
  REQUIRE(bv.byteStride == 0);
  std::vector<float> out(n);
  std::memcpy(out.data(), m.buffers[static_cast<size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset, n * 4);
  return out;
}

// The pose at time t when every channel has a key there (checked): no interpolation needed.
std::vector<NodeTrs> pose_at_key_time(const Reference& ref, const tinygltf::Animation& anim, double t) {
  std::vector<NodeTrs> pose = ref.rest;
  for (const auto& ch : anim.channels) {
    const auto& s = anim.samplers[static_cast<size_t>(ch.sampler)];
    const std::vector<float> times = floats(ref.model, s.input), values = floats(ref.model, s.output);
    size_t k = 0;
    while (k < times.size() && std::fabs(times[k] - t) > 1e-4) ++k;
    REQUIRE_MESSAGE(k < times.size(), "no key near t=" << t);
    NodeTrs& n = pose[static_cast<size_t>(ch.target_node)];
    if (ch.target_path == "translation") n.t = {values[3 * k], values[3 * k + 1], values[3 * k + 2]};
    if (ch.target_path == "scale") n.s = {values[3 * k], values[3 * k + 1], values[3 * k + 2]};
    if (ch.target_path == "rotation") n.r = {values[4 * k], values[4 * k + 1], values[4 * k + 2], values[4 * k + 3]};
  }
  return pose;
}

// The name the reader gives a node: its own, or joint_<index> (these files have no duplicates).
std::string expected_name(const Reference& ref, int node) {
  const std::string& n = ref.model.nodes[static_cast<size_t>(node)].name;
  return n.empty() ? "joint_" + std::to_string(node) : n;
}

// Largest distance between our FK and the reference, and the skeleton's bounding-box diagonal.
struct Comparison {
  double max_error = 0, size = 0;
};

Comparison compare(const Reference& ref, const Skeleton& sk, const Motion& motion, int frame,
                   const std::vector<NodeTrs>& pose) {
  const WorldPose ours = world_pose(sk, motion, frame);
  Comparison c;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (int node : ref.model.skins[0].joints) {
    const int j = sk.find(expected_name(ref, node));
    REQUIRE_MESSAGE(j >= 0, "joint for node " << node << " not found");
    const Vec3 want = world_position(ref, pose, node);
    c.max_error = std::max(c.max_error, length(ours.positions[static_cast<size_t>(j)] - want));
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], want[a]), hi[a] = std::max(hi[a], want[a]);
  }
  c.size = length(hi - lo);
  return c;
}

void check_real_file(const std::string& file, size_t expected_joints, double key_fps, const std::vector<int>& frames) {
  const Reference ref = load_reference(shared_data(file));
  REQUIRE(ref.model.skins.size() >= 1);
  CHECK(ref.model.skins[0].joints.size() == expected_joints);
  GltfReadOptions opt;
  opt.sample_fps = key_fps;
  auto asset = read_gltf_file(shared_data(file), opt);
  REQUIRE_MESSAGE(asset, asset.message());
  CHECK(static_cast<size_t>(asset->skeleton.joint_count()) == expected_joints);
  CHECK(asset->rest_pose.frame_count() == 1);
  const Comparison rest = compare(ref, asset->skeleton, asset->rest_pose, 0, ref.rest);
  CHECK(rest.size > 0);
  CHECK_MESSAGE(rest.max_error <= 1e-4 * rest.size, file << " rest error " << rest.max_error << " size " << rest.size);
  REQUIRE(asset->animations.size() == ref.model.animations.size());
  const Clip& clip = asset->animations[0];
  for (int f : frames) {
    REQUIRE(f < clip.motion.frame_count());
    const auto pose = pose_at_key_time(ref, ref.model.animations[0], f / key_fps);
    const Comparison c = compare(ref, clip.skeleton, clip.motion, f, pose);
    CHECK_MESSAGE(c.max_error <= 1e-4 * c.size, file << " frame " << f << " error " << c.max_error << " size " << c.size);
  }
}

Result<GltfAsset> read_fixture(const std::string& name, double fps = 30.0) {
  GltfReadOptions opt;
  opt.sample_fps = fps;
  return read_gltf_file(fixture("gltf/" + name), opt);
}

bool near(Vec3 a, Vec3 b, double tol = 1e-6) { return length(a - b) <= tol; }

}  // namespace

// ---- Real files ----------------------------------------------------------------------------

TEST_CASE("Fox.glb: 24 joints and animations Survey, Walk, Run") {
  auto asset = read_gltf_file(shared_data("gltf/Fox.glb"));
  REQUIRE_MESSAGE(asset, asset.message());
  CHECK(asset->skeleton.joint_count() == 24);
  REQUIRE(asset->animations.size() == 3);
  CHECK(asset->animations[0].name == "Survey");
  CHECK(asset->animations[1].name == "Walk");
  CHECK(asset->animations[2].name == "Run");
  // Walk's last key is at 0.7083 s: floor(0.7083 * 30) + 1 = 22 frames.
  CHECK(asset->animations[1].motion.frame_count() == 22);
  CHECK(asset->skeleton.name(0) == "_rootJoint");
}

TEST_CASE("glTF clips state +Y up, which the analysis takes instead of its guess") {
  // glTF is +Y up by its specification: the analysis takes that instead of its guess.
  auto asset = read_gltf_file(shared_data("gltf/Fox.glb"));
  REQUIRE_MESSAGE(asset, asset.message());
  const Clip& walk = asset->animations[1];
  REQUIRE(walk.up.has_value());
  CHECK(*walk.up == UpAxis::Y);
  CHECK(analyze_skeleton(walk.skeleton, walk.motion, walk.source, walk.up).up == UpAxis::Y);
  auto poses = load_pose_sources(shared_data("gltf/Fox.glb"));
  REQUIRE_MESSAGE(poses, poses.message());
  for (const Clip& c : *poses) CHECK_MESSAGE((c.up && *c.up == UpAxis::Y), c.name);
}

TEST_CASE("Fox.glb: rest and key frames of Survey match the glTF world transforms") {
  check_real_file("gltf/Fox.glb", 24, 24.0, {1, 40, 82});
}

TEST_CASE("CesiumMan.glb: 19 joints, one animation, world positions match through Z_UP and Armature") {
  // Keys sit at (k + 1) / 24 s, so frames 1.. are key times.
  check_real_file("gltf/CesiumMan.glb", 19, 24.0, {1, 20, 48});
  auto asset = read_gltf_file(shared_data("gltf/CesiumMan.glb"));
  REQUIRE(asset);
  CHECK(asset->animations.size() == 1);
}

TEST_CASE("BrainStem.glb: 18 unnamed joints get joint_<node> names and match the glTF world transforms") {
  // Keys every 1/37.5 s.
  check_real_file("gltf/BrainStem.glb", 18, 37.5, {3, 600, 1308});
  auto asset = read_gltf_file(shared_data("gltf/BrainStem.glb"));
  REQUIRE(asset);
  int generated = 0;
  for (const auto& n : asset->skeleton.names()) generated += n.rfind("joint_", 0) == 0;
  CHECK(generated > 0);
}

// ---- Resampling on hand-made fixtures ---------------------------------------------------------

TEST_CASE("LINEAR translation gives the midpoint at mid time") {
  auto a = read_fixture("linear.gltf", 2.0);
  REQUIRE_MESSAGE(a, a.message());
  REQUIRE(a->animations.size() == 1);
  const Motion& m = a->animations[0].motion;
  REQUIRE(m.frame_count() == 3);  // t = 0, 0.5, 1
  CHECK(near(m.translation(1, 0), {1, 2, 3}));
  CHECK(near(m.translation(2, 0), {2, 4, 6}));
}

TEST_CASE("LINEAR rotation slerps: half way from 0 to 90 degrees about z is 45 degrees") {
  auto a = read_fixture("linear.gltf", 2.0);
  REQUIRE(a);
  const Motion& m = a->animations[0].motion;
  CHECK(angle_between_rad(m.rotation(1, 1), axis_angle({0, 0, 1}, kPi / 4)) < 1e-6);
}

TEST_CASE("frame count is floor(duration * fps) + 1, covering the last key") {
  auto a30 = read_fixture("linear.gltf", 30.0);
  auto a7 = read_fixture("linear.gltf", 7.0);
  REQUIRE(a30);
  REQUIRE(a7);
  CHECK(a30->animations[0].motion.frame_count() == 31);
  CHECK(a7->animations[0].motion.frame_count() == 8);
  CHECK(a7->animations[0].motion.frame_time_s() == doctest::Approx(1.0 / 7.0));
}

TEST_CASE("STEP holds each key until the next") {
  auto a = read_fixture("step.gltf", 4.0);
  REQUIRE_MESSAGE(a, a.message());
  const Motion& m = a->animations[0].motion;
  REQUIRE(m.frame_count() == 5);
  for (int f = 0; f < 4; ++f) CHECK(near(m.translation(f, 0), {1, 1, 1}));
  CHECK(near(m.translation(4, 0), {5, 5, 5}));
}

TEST_CASE("CUBICSPLINE follows the Hermite curve with tangents scaled by the key interval") {
  auto a = read_fixture("cubic.gltf", 1.0);
  REQUIRE_MESSAGE(a, a.message());
  const Motion& m = a->animations[0].motion;
  REQUIRE(m.frame_count() == 3);
  // Keys t=0: v0=(0,0,0), out0=(1,4,0); t=2: in1=(2,0,0), v1=(1,0,0). At t=1: u=0.5, dt=2,
  // h00=h01=0.5, h10=0.125, h11=-0.125:
  // p = 0.5 v0 + 0.125*2 out0 + 0.5 v1 - 0.125*2 in1 = (0.25,1,0) + (0.5,0,0) - (0.5,0,0) = (0.25,1,0).
  CHECK(near(m.translation(1, 0), {0.25, 1, 0}));
  CHECK(near(m.translation(0, 0), {0, 0, 0}));  // the value, not the in-tangent (9,9,9)
  CHECK(near(m.translation(2, 0), {1, 0, 0}));  // not the out-tangent (7,7,7)
}

TEST_CASE("normalized SHORT rotation keys decode as signed: (0,0,-23170,23170) is -90 degrees about z") {
  auto a = read_fixture("normalized_short.gltf", 1.0);
  REQUIRE_MESSAGE(a, a.message());
  const Motion& m = a->animations[0].motion;
  REQUIRE(m.frame_count() == 2);
  CHECK(angle_between_rad(m.rotation(0, 1), Quat{}) < 1e-9);
  CHECK(angle_between_rad(m.rotation(1, 1), axis_angle({0, 0, 1}, -kPi / 2)) < 1e-6);
}

// ---- Skeleton mapping ------------------------------------------------------------------------

TEST_CASE("uniform scale is baked into child offsets and a non-joint ancestor folds into the root") {
  auto a = read_fixture("scaled.gltf", 1.0);
  REQUIRE_MESSAGE(a, a.message());
  const Skeleton& sk = a->skeleton;
  REQUIRE(sk.joint_count() == 3);
  // world: translate (10,0,0), Rz 90; hip scale 2; knee 1 along x; foot 1 along y.
  // knee = (10,0,0) + Rz90 (2,0,0) = (10,2,0); foot = knee + Rz90 (0,2,0) = (8,2,0).
  CHECK(near(sk.rest_offset(sk.find("knee")), {2, 0, 0}));
  const WorldPose rest = world_pose(sk, a->rest_pose, 0);
  CHECK(near(rest.positions[static_cast<size_t>(sk.find("hip"))], {10, 0, 0}));
  CHECK(near(rest.positions[static_cast<size_t>(sk.find("knee"))], {10, 2, 0}));
  CHECK(near(rest.positions[static_cast<size_t>(sk.find("foot"))], {8, 2, 0}));
}

TEST_CASE("animated uniform scale is baked per frame") {
  auto a = read_fixture("scaled.gltf", 1.0);
  REQUIRE(a);
  const Clip& c = a->animations[0];
  REQUIRE(c.motion.frame_count() == 2);
  // At t=1 the hip's scale is 3: knee = (10,3,0), foot = (10,3,0) + Rz90 (0,3,0) = (7,3,0).
  const WorldPose p = world_pose(c.skeleton, c.motion, 1);
  CHECK(near(p.positions[static_cast<size_t>(c.skeleton.find("knee"))], {10, 3, 0}));
  CHECK(near(p.positions[static_cast<size_t>(c.skeleton.find("foot"))], {7, 3, 0}));
}

TEST_CASE("an animated non-joint ancestor moves the skeleton") {
  auto a = read_fixture("scaled.gltf", 1.0);
  REQUIRE(a);
  REQUIRE(a->animations.size() == 2);
  const Clip& c = a->animations[1];
  CHECK(c.name == "slide");
  // At t=1 "world" is at (20,0,0): hip there, foot at (18,2,0) as in the rest pose shifted by 10.
  const WorldPose p = world_pose(c.skeleton, c.motion, 1);
  CHECK(near(p.positions[static_cast<size_t>(c.skeleton.find("hip"))], {20, 0, 0}));
  CHECK(near(p.positions[static_cast<size_t>(c.skeleton.find("foot"))], {18, 2, 0}));
}

TEST_CASE("non-uniform scale loads with a warning") {
  auto a = read_fixture("nonuniform_scale.gltf");
  REQUIRE_MESSAGE(a, a.message());
  bool warned = false;
  for (const auto& w : a.warnings) warned |= w.find("non-uniform") != std::string::npos;
  CHECK(warned);
  // Geometric mean of (1,2,4) is 2: the tip sits 2 along x.
  CHECK(near(a->skeleton.rest_offset(1), {2, 0, 0}));
}

TEST_CASE("a node matrix is decomposed and joints are sorted parents first") {
  auto a = read_fixture("matrix.gltf");
  REQUIRE_MESSAGE(a, a.message());
  const Skeleton& sk = a->skeleton;
  REQUIRE(sk.joint_count() == 2);
  CHECK(sk.name(0) == "root");  // the skin lists "end" first
  CHECK(sk.parent(1) == 0);
  // Matrix: Rx(90) then (1,2,3); end at (0,1,0) lands at (1,2,3) + (0,0,1).
  const WorldPose p = world_pose(sk, a->rest_pose, 0);
  CHECK(near(p.positions[0], {1, 2, 3}));
  CHECK(near(p.positions[1], {1, 2, 4}));
}

TEST_CASE("several roots get a synthetic root; unnamed and duplicate names become unique") {
  auto a = read_fixture("two_roots_names.gltf");
  REQUIRE_MESSAGE(a, a.message());
  const Skeleton& sk = a->skeleton;
  REQUIRE(sk.joint_count() == 4);
  CHECK(sk.name(0) == "skin_root");
  CHECK(sk.find("joint_0") == 1);
  CHECK(sk.find("bone") == 2);
  CHECK(sk.find("bone_2") == 3);
  CHECK(sk.parent(3) == 0);
  CHECK(near(world_pose(sk, a->rest_pose, 0).positions[3], {0, 0, 3}));
}

TEST_CASE("a GLB fixture loads like its .gltf twin") {
  auto a = read_fixture("tiny.glb", 2.0);
  REQUIRE_MESSAGE(a, a.message());
  REQUIRE(a->animations.size() == 1);
  CHECK(near(a->animations[0].motion.translation(1, 0), {1, 2, 3}));
}

// ---- Failures: one fixture per failure mode, each with its message ---------------------------

TEST_CASE("each broken fixture fails with a one-line message naming the problem") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad_no_skin.gltf", "file has no skin; expected at least 1 skin, found 0 skins"},
      {"bad_accessor_index.gltf", "animation 'bad' channel 0 (sampler 0) output: accessor index out of range"},
      {"bad_accessor_count.gltf", "accessor 1 runs past the end of bufferView 1"},
      {"bad_absurd_count.gltf", "accessor 1 has an absurd count"},
      {"bad_view_past_buffer.gltf", "bufferView 1 runs past the end of buffer 0"},
      {"bad_view_index.gltf", "input: accessor 0: bufferView index out of range"},
      {"bad_nan_key.gltf", "accessor 1 element 1 is not finite"},
      {"bad_decreasing_times.gltf", "key times decrease at key 1"},
      {"bad_count_mismatch.gltf", "output count does not match the input count; expected 2, found 3"},
      {"bad_interpolation.gltf", "unknown interpolation; expected LINEAR, STEP or CUBICSPLINE, found 'BOUNCY'"},
      {"bad_output_type.gltf", "accessor 1 has the wrong type; expected VEC3"},
      {"bad_sampler_index.gltf", "channel 0: sampler index out of range"},
      {"bad_target_node.gltf", "channel 0: target node out of range"},
      {"bad_too_long.gltf", "animation 'bad' is too long to resample"},
      {"bad_joint_node.gltf", "skin 0 joint 2 names a missing node"},
      {"bad_cycle.gltf", "cycle"},
      {"bad_node_translation.gltf", "node 1 has a bad translation; expected 3 numbers, found 2"},
      {"bad_truncated.glb", "GLB header length differs from the file size"},
      {"bad_magic.glb", "not a GLB file (bad magic); expected 'glTF', found 'glTX'"},
      {"bad_chunk_length.glb", "GLB chunk 0 runs past the end of the file"},
      {"bad_not_json.gltf", "tinygltf could not parse the file"},
  };
  for (const auto& [file, needle] : cases) {
    CAPTURE(file);
    auto a = read_fixture(file);
    REQUIRE_FALSE(a);
    CHECK_MESSAGE(a.message().find(needle) != std::string::npos, a.message());
    CHECK(a.message().rfind(fixture("gltf/" + file) + ": ", 0) == 0);
    CHECK(a.message().find('\n') == std::string::npos);
  }
}

TEST_CASE("a missing file fails before parsing") {
  auto a = read_gltf_file(fixture("gltf/does_not_exist.glb"));
  REQUIRE_FALSE(a);
  CHECK(a.message().find("cannot open file; expected an existing file, found no such file") != std::string::npos);
}

TEST_CASE("the file size cap applies before parsing") {
  GltfReadOptions opt;
  opt.max_file_bytes = 100;
  auto a = read_gltf_file(fixture("gltf/linear.gltf"), opt);
  REQUIRE_FALSE(a);
  CHECK(a.message().find("file is too large; expected at most 100 bytes") != std::string::npos);
}

TEST_CASE("a skin index beyond the file's skins is an error") {
  GltfReadOptions opt;
  opt.skin = 3;
  auto a = read_gltf_file(fixture("gltf/linear.gltf"), opt);
  REQUIRE_FALSE(a);
  CHECK(a.message().find("skin index out of range; expected 0..1 (exclusive), found 3") != std::string::npos);
}

TEST_CASE("a non-positive sample rate is an error") {
  GltfReadOptions opt;
  opt.sample_fps = 0;
  auto a = read_gltf_file(fixture("gltf/linear.gltf"), opt);
  REQUIRE_FALSE(a);
  CHECK(a.message().find("bad sample rate") != std::string::npos);
}

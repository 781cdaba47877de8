// Skinned meshes from glTF: a hand-made strip (two joints, four vertices) whose skinned
// positions are computed by hand, the scale correction, the real assets' rest poses against
// the file's own vertices, and one tiny broken fixture per failure or warning.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/gltf_mesh.h"
#include "engine/skinning.h"
#include "engine/text_escape.h"
#include "tests/test_paths.h"

using namespace p2m::engine;
using p2m::test::fixture;
using p2m::test::shared_data;

namespace {

bool near(Vec3 a, Vec3 b, double tol = 1e-6) { return length(a - b) <= tol; }

Vec3 vertex(const MeshPrimitive& p, int v) { return {p.positions[v * 3], p.positions[v * 3 + 1], p.positions[v * 3 + 2]}; }

bool has_warning(const std::vector<std::string>& warnings, const std::string& needle) {
  for (const std::string& w : warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("the strip fixture: attributes, material, texture and joints as written") {
  auto m = read_gltf_mesh(fixture("gltf/mesh.gltf"));
  REQUIRE_MESSAGE(m, m.message());
  CHECK(m.warnings.empty());
  REQUIRE(m->primitives.size() == 1);
  const MeshPrimitive& p = m->primitives[0];
  CHECK(p.vertex_count() == 4);
  CHECK(p.indices == std::vector<std::uint32_t>{0, 2, 3, 2, 1, 3});
  CHECK(near(vertex(p, 1), {2, 0, 0}));
  CHECK(p.base_colour[1] == doctest::Approx(0.5));
  REQUIRE(p.texture == 0);
  REQUIRE(m->textures.size() == 1);
  const MeshTexture& t = m->textures[0];
  CHECK(t.width == 2);
  CHECK(t.height == 2);
  // red, green / blue, white
  CHECK(std::vector<int>(t.rgba.begin(), t.rgba.begin() + 4) == std::vector<int>{255, 0, 0, 255});
  CHECK(std::vector<int>(t.rgba.begin() + 8, t.rgba.begin() + 12) == std::vector<int>{0, 0, 255, 255});
  CHECK(p.uvs.size() == 8);
  // Normals from the triangles (the file has none): the strip lies in z = 0 and its triangles
  // (0,2,3), (2,1,3) turn clockwise seen from +z, so they face -z.
  CHECK(near({p.normals[0], p.normals[1], p.normals[2]}, {0, 0, -1}));
  CHECK(m->joint_names == std::vector<std::string>{"root", "tip"});
  CHECK(p.joints[1 * 4] == 1);
  CHECK(p.weights[2 * 4] == doctest::Approx(0.5));
}

TEST_CASE("skinning the strip: rest pose unchanged, the bent tip by hand") {
  auto m = read_gltf_mesh(fixture("gltf/mesh.gltf"));
  auto a = read_gltf_file(fixture("gltf/mesh.gltf"), {.sample_fps = 1.0});
  REQUIRE_MESSAGE(m, m.message());
  REQUIRE_MESSAGE(a, a.message());
  REQUIRE(check_mesh_binding(*m, a->skeleton, "mesh.gltf"));
  const std::vector<Vec3> rest = skinned_positions(*m, a->skeleton, a->rest_pose, 0);
  for (int v = 0; v < 4; ++v) CHECK(near(rest[v], vertex(m->primitives[0], v)));
  // Frame 1 of "bend": the tip (at x = 1) turned 90 deg about z. v1 (2,0,0) rides the tip to
  // (1,1,0); v2 (1,0.5,0) is half root (1,0.5,0), half tip (0.5,0,0): (0.75,0.25,0).
  REQUIRE(a->animations.size() == 1);
  const std::vector<Vec3> bent = skinned_positions(*m, a->skeleton, a->animations[0].motion, 1);
  CHECK(near(bent[0], {0, 0, 0}));
  CHECK(near(bent[1], {1, 1, 0}));
  CHECK(near(bent[2], {0.75, 0.25, 0}));
  CHECK(near(bent[3], {1.25, -0.25, 0}));  // half (1,-0.5,0), half (1.5,0,0)
}

TEST_CASE("a scaled root: the bind puts back the scale the skeleton leaves out") {
  // Root scale 2: our skeleton has no scale, the inverse bind matrices divide by 2; the rest
  // pose must still reproduce the file's vertices.
  auto m = read_gltf_mesh(fixture("gltf/mesh_scaled.gltf"));
  auto a = read_gltf_file(fixture("gltf/mesh_scaled.gltf"));
  REQUIRE_MESSAGE(m, m.message());
  REQUIRE_MESSAGE(a, a.message());
  const std::vector<Vec3> rest = skinned_positions(*m, a->skeleton, a->rest_pose, 0);
  for (int v = 0; v < 4; ++v) CHECK(near(rest[v], vertex(m->primitives[0], v)));
}

TEST_CASE("the Fox: its rest pose reproduces the bind-pose vertices") {
  // The Fox is exported with its rest pose as the bind pose (CesiumMan and BrainStem are not:
  // tests/render/skinning_reference_test.py checks those against numpy), so skinning at rest
  // must give back the file's POSITION, within float precision of the model's size.
  auto m = read_gltf_mesh(shared_data("gltf/Fox.glb"));
  auto a = read_gltf_file(shared_data("gltf/Fox.glb"));
  REQUIRE_MESSAGE(m, m.message());
  REQUIRE_MESSAGE(a, a.message());
  REQUIRE(check_mesh_binding(*m, a->skeleton, "Fox.glb"));
  const std::vector<Vec3> rest = skinned_positions(*m, a->skeleton, a->rest_pose, 0);
  double size = 0, worst = 0;
  size_t at = 0;
  for (const MeshPrimitive& p : m->primitives)
    for (int v = 0; v < p.vertex_count(); ++v, ++at) {
      size = std::max(size, length(vertex(p, v)));
      worst = std::max(worst, length(rest[at] - vertex(p, v)));
    }
  CHECK(size > 10);
  CHECK(worst <= 1e-4 * size);
}

TEST_CASE("the Fox: its texture, one primitive, 24 joints") {
  auto m = read_gltf_mesh(shared_data("gltf/Fox.glb"));
  REQUIRE_MESSAGE(m, m.message());
  CHECK(m->joint_names.size() == 24);
  REQUIRE(!m->primitives.empty());
  REQUIRE(m->primitives[0].texture >= 0);
  CHECK(m->textures[0].width > 0);
  CHECK(m->primitives[0].uvs.size() == m->primitives[0].positions.size() / 3 * 2);
}

TEST_CASE("weights that do not sum to one are normalized with a warning") {
  auto m = read_gltf_mesh(fixture("gltf/mesh_weights_half.gltf"));
  REQUIRE_MESSAGE(m, m.message());
  CHECK(has_warning(m.warnings, "weights of 2 vertices do not sum to 1; normalized"));
  const MeshPrimitive& p = m->primitives[0];
  CHECK(p.weights[0] == doctest::Approx(1));      // 0.5 alone
  CHECK(p.weights[2 * 4] == doctest::Approx(0.5));  // 0.25 + 0.25
}

TEST_CASE("a vertex without any weight binds to the root with a warning") {
  auto m = read_gltf_mesh(fixture("gltf/mesh_weights_zero.gltf"));
  REQUIRE_MESSAGE(m, m.message());
  CHECK(has_warning(m.warnings, "1 vertices have no non-zero weight; bound to the root joint 'root'"));
  CHECK(m->primitives[0].joints[0] == 0);
  CHECK(m->primitives[0].weights[0] == 1.0f);
}

TEST_CASE("more than four influences (JOINTS_1/WEIGHTS_1): the four largest, renormalized") {
  // v0: j0 .1, j1 .3, j2 .05, j3 .15 (set 0), j4 .25, j5 .15 (set 1). Kept: j1 .3, j4 .25,
  // j3 .15, j5 .15, renormalized by their sum .85.
  auto m = read_gltf_mesh(fixture("gltf/mesh_six_weights.gltf"));
  REQUIRE_MESSAGE(m, m.message());
  CHECK(has_warning(m.warnings, "1 vertices have more than 4 joint influences; the 4 largest are kept and renormalized"));
  const MeshPrimitive& p = m->primitives[0];
  const std::vector<int> joints(p.joints.begin(), p.joints.begin() + 4);
  CHECK(joints == std::vector<int>{1, 4, 3, 5});
  CHECK(p.weights[0] == doctest::Approx(0.3 / 0.85));
  CHECK(p.weights[1] == doctest::Approx(0.25 / 0.85));
  CHECK(p.weights[2] == doctest::Approx(0.15 / 0.85));
  CHECK(p.weights[3] == doctest::Approx(0.15 / 0.85));
}

TEST_CASE("each broken mesh fixture fails with a message naming the file and accessor") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"mesh_bad_ibm_singular.gltf", "skin 0 inverseBindMatrices: accessor 5 matrix 1 is singular"},
      {"mesh_bad_ibm_nan.gltf", "skin 0 inverseBindMatrices: accessor 5 element 1 is not finite"},
      {"mesh_bad_ibm_short.gltf", "inverseBindMatrices: accessor 5 is too short; expected 2 matrices (one per joint), found 1"},
      {"mesh_bad_no_position.gltf", "mesh 0 'strip' primitive 0 has no POSITION"},
      {"mesh_bad_short_weights.gltf", "primitive 0 WEIGHTS_0: accessor 2 is too short; expected 4 elements (the POSITION count), found 2"},
      {"mesh_bad_no_weights.gltf", "primitive 0 has JOINTS_0 without WEIGHTS_0"},
      {"mesh_bad_weights_past_view.gltf", "WEIGHTS_0: accessor 2 runs past the end of bufferView"},
      {"mesh_bad_joint_range.gltf", "JOINTS_0: accessor 1 vertex 1 names joint 7; expected an index below 2 (the skin's joint count)"},
      {"mesh_bad_negative_weight.gltf", "WEIGHTS_0: accessor 2 vertex 2 has a negative weight"},
      {"mesh_bad_index_range.gltf", "indices: accessor 4 element 4 is out of range; expected < 4 (the vertex count), found 9"},
  };
  for (const auto& [file, needle] : cases) {
    CAPTURE(file);
    auto m = read_gltf_mesh(fixture("gltf/" + file));
    REQUIRE_FALSE(m);
    CHECK(m.message().rfind(fixture("gltf/" + file), 0) == 0);  // names the file first
    CHECK_MESSAGE(m.message().find(needle) != std::string::npos, m.message());
    CHECK(m.message().find('\n') == std::string::npos);
  }
}

TEST_CASE("a skeleton that is not the mesh's is refused, naming the first differing joint") {
  auto m = read_gltf_mesh(fixture("gltf/mesh.gltf"));
  auto other = read_gltf_file(fixture("gltf/scaled.gltf"));
  REQUIRE(m);
  REQUIRE(other);
  const p2m::Status s = check_mesh_binding(*m, other->skeleton, "other.bvh");
  REQUIRE_FALSE(s);
  CHECK_MESSAGE(s.message().find("other.bvh: skeleton does not match the mesh of") == 0, s.message());
  CHECK(s.message().find("expected 2 joints") != std::string::npos);
}

TEST_CASE("messages quoting file bytes stay printable UTF-8") {
  // A control character in a mesh name (valid JSON) reaches our own message ...
  std::string json =
      R"({"asset":{"version":"2.0"},"nodes":[{"name":"r","mesh":0,"skin":0}],"skins":[{"joints":[0]}],)"
      R"("meshes":[{"name":"bad\u0007name","primitives":[{"attributes":{}}]}]})";
  auto m = read_gltf_mesh_bytes({reinterpret_cast<const unsigned char*>(json.data()), json.size()}, "mem.gltf");
  REQUIRE_FALSE(m);
  CHECK_MESSAGE(m.message().find("mesh 0 'bad\\x07name' primitive 0 has no POSITION") != std::string::npos, m.message());
  // ... and invalid UTF-8 reaches tinygltf's parse error, which quotes the bytes it last read.
  json = "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"name\":\"\xff\xfe\"}]}";
  m = read_gltf_mesh_bytes({reinterpret_cast<const unsigned char*>(json.data()), json.size()}, "mem.gltf");
  REQUIRE_FALSE(m);
  CHECK(p2m::is_printable_utf8(m.message()));
  CHECK_MESSAGE(m.message().find("\\xFF") != std::string::npos, m.message());
}

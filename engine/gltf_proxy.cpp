// glTF writer, proxy case: a skeleton without a mesh (BVH) becomes a character that imports as
// one — joints as nodes, a mesh of one tapered shape per bone rigidly skinned to the bone's parent
// joint, and the clip as its animation. (A skeleton-only glTF imports as empties in Blender/Godot.)
#include <algorithm>
#include <array>

#include "engine/gltf_build.h"
#include "engine/gltf_writer.h"
#include "engine/kinematics.h"

namespace p2m::engine {
namespace {

// A bone's shape: widest a fifth of the way from the parent joint, tapering to a point at the child.
constexpr double kWaist = 0.2, kRadius = 0.1;
constexpr double kMinBone = 1e-4;  // of the skeleton's size: shorter bones (zero offsets) get no shape

struct ProxyMesh {
  std::vector<float> positions, normals;  // per vertex, flat-shaded (3 vertices per triangle)
  std::vector<uint16_t> joints;           // 4 per vertex: the bone's parent joint, then 0
  std::vector<float> weights;             // 4 per vertex: 1 0 0 0
};

void add_triangle(ProxyMesh* m, Vec3 a, Vec3 b, Vec3 c, int joint) {
  const Vec3 n = normalize(cross(b - a, c - a));
  for (const Vec3& v : {a, b, c}) {
    m->positions.insert(m->positions.end(), {float(v.x), float(v.y), float(v.z)});
    m->normals.insert(m->normals.end(), {float(n.x), float(n.y), float(n.z)});
    m->joints.insert(m->joints.end(), {uint16_t(joint), 0, 0, 0});
    m->weights.insert(m->weights.end(), {1.f, 0.f, 0.f, 0.f});
  }
}

// Two unit vectors perpendicular to d and to each other.
void perpendiculars(Vec3 d, Vec3* u, Vec3* v) {
  const Vec3 helper = std::fabs(d.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  *u = normalize(cross(d, helper));
  *v = cross(d, *u);
}

ProxyMesh build_mesh(const Skeleton& sk, const WorldPose& rest, double size) {
  ProxyMesh m;
  for (int c = 0; c < sk.joint_count(); ++c) {
    const int p = sk.parent(c);
    if (p < 0) continue;
    const Vec3 a = rest.positions[size_t(p)], b = rest.positions[size_t(c)];
    const double len = length(b - a);
    if (len < kMinBone * size) continue;
    const Vec3 d = (b - a) / len;
    Vec3 u, v;
    perpendiculars(d, &u, &v);
    const Vec3 waist = a + d * (kWaist * len);
    const double r = kRadius * len;
    const std::array<Vec3, 4> ring{waist + u * r, waist + v * r, waist - u * r, waist - v * r};
    for (int k = 0; k < 4; ++k) {
      const Vec3 r0 = ring[size_t(k)], r1 = ring[size_t((k + 1) % 4)];
      add_triangle(&m, a, r1, r0, p);  // outward: counter-clockwise seen from outside
      add_triangle(&m, r0, r1, b, p);
    }
  }
  return m;
}

int add_joint_accessor(tinygltf::Model* model, const std::vector<uint16_t>& joints, bool bytes) {
  tinygltf::Accessor acc;
  if (bytes) {
    std::vector<uint8_t> small(joints.begin(), joints.end());
    acc.bufferView = gltf_build::add_view(model, small.data(), small.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  } else {
    acc.bufferView = gltf_build::add_view(model, joints.data(), joints.size() * 2, TINYGLTF_TARGET_ARRAY_BUFFER);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  }
  acc.type = TINYGLTF_TYPE_VEC4;
  acc.count = joints.size() / 4;
  model->accessors.push_back(acc);
  return int(model->accessors.size()) - 1;
}

}  // namespace

Status write_gltf_proxy(const std::string& out_path, const Clip& clip, const GltfWriteOptions& options) {
  if (!gltf_build::is_gltf_path(out_path))
    return Status::error(format_error(out_path, 0, "unsupported output type", "a .glb or .gltf file"));
  const Skeleton& sk = clip.skeleton;
  const int n = sk.joint_count();
  if (clip.motion.frame_count() < 1 || clip.motion.joint_count() != n)
    return Status::error(format_error(out_path, 0, "nothing to write", "a clip with frames", "an empty clip"));
  if (n > 65535)
    return Status::error(format_error(out_path, 0, "too many joints for a skin", "at most 65535", std::to_string(n)));
  const WorldPose rest = world_pose(sk, Motion::rest_pose(sk), 0);
  const double size = gltf_build::rest_extent(sk);
  const ProxyMesh mesh = build_mesh(sk, rest, size);
  if (mesh.positions.empty())
    return Status::error(format_error(clip.source, 0, "the skeleton has no bone to draw", "two joints apart", "none"));

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Pose2Motion Studio (p2m)";
  for (int j = 0; j < n; ++j) {
    tinygltf::Node node;
    node.name = sk.name(j);
    const Vec3 t = sk.rest_offset(j);
    const Quat r = sk.rest_rotation(j);
    if (length(t) > 0) node.translation = {t.x, t.y, t.z};
    if (r.w != 1) node.rotation = {r.x, r.y, r.z, r.w};
    for (int c : sk.children(j)) node.children.push_back(c);
    model.nodes.push_back(node);
  }
  // The skinned mesh sits at the scene root with no transform of its own (glTF 2.0, 3.7.3.3).
  tinygltf::Node mesh_node;
  mesh_node.name = "proxy_mesh";
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  model.nodes.push_back(mesh_node);
  tinygltf::Scene scene;
  scene.name = clip.name;
  scene.nodes = {0, n};
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = 0;
  prim.attributes["POSITION"] = gltf_build::add_float_accessor(&model, mesh.positions, TINYGLTF_TYPE_VEC3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["NORMAL"] = gltf_build::add_float_accessor(&model, mesh.normals, TINYGLTF_TYPE_VEC3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["JOINTS_0"] = add_joint_accessor(&model, mesh.joints, n <= 256);
  prim.attributes["WEIGHTS_0"] = gltf_build::add_float_accessor(&model, mesh.weights, TINYGLTF_TYPE_VEC4, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  tinygltf::Mesh gm;
  gm.name = "proxy_bones";
  gm.primitives.push_back(prim);
  model.meshes.push_back(gm);
  tinygltf::Material mat;
  mat.name = "proxy";
  mat.pbrMetallicRoughness.baseColorFactor = {0.80, 0.55, 0.30, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  model.materials.push_back(mat);

  // Inverse bind matrices: the inverse of each joint's rest world transform (rotation + offset).
  std::vector<float> ibm;
  for (int j = 0; j < n; ++j) {
    const Mat3 rt = transpose(to_matrix(rest.rotations[size_t(j)]));
    const Vec3 t = -(rt * rest.positions[size_t(j)]);
    for (int c = 0; c < 3; ++c) ibm.insert(ibm.end(), {float(rt[0][c]), float(rt[1][c]), float(rt[2][c]), 0.f});
    ibm.insert(ibm.end(), {float(t.x), float(t.y), float(t.z), 1.f});
  }
  tinygltf::Skin skin;
  skin.name = "skeleton";
  skin.skeleton = 0;
  skin.inverseBindMatrices = gltf_build::add_float_accessor(&model, ibm, TINYGLTF_TYPE_MAT4, false);
  for (int j = 0; j < n; ++j) skin.joints.push_back(j);
  model.skins.push_back(skin);

  const int frames = clip.motion.frame_count();
  const double tol = 1e-6 * size;
  std::vector<gltf_build::NodeTrack> tracks(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    tracks[size_t(j)].node = j;
    bool moves = false;
    for (int f = 0; f < frames; ++f) {
      tracks[size_t(j)].rotations.push_back(clip.motion.rotation(f, j));
      tracks[size_t(j)].translations.push_back(clip.motion.translation(f, j));
      moves = moves || length(clip.motion.translation(f, j) - sk.rest_offset(j)) > tol;
    }
    if (!moves) tracks[size_t(j)].translations.clear();
  }
  gltf_build::add_animation(&model, options.animation_name.empty() ? clip.name : options.animation_name,
                            clip.motion.frame_time_s(), frames, tracks);
  return gltf_build::write_model(out_path, model);
}

}  // namespace p2m::engine

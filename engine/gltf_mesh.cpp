// glTF skinned meshes: tinygltf's model (loaded with the same checks as the skeleton reader),
// every accessor decoded through the bounds-checked decoder, then per-vertex influences reduced
// to four, normalized and mapped from skin slots to skeleton joints.
#include "engine/gltf_mesh.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "engine/gltf_detail.h"
#include "engine/image_decode.h"
#include "engine/text_escape.h"

namespace p2m::engine {

AffineMap operator*(const AffineMap& a, const AffineMap& b) { return {a.linear * b.linear, a.linear * b.translation + a.translation}; }

int SkinnedMesh::vertex_count() const {
  int n = 0;
  for (const MeshPrimitive& p : primitives) n += p.vertex_count();
  return n;
}

namespace {

using namespace gltf_detail;

// Weights summing to within this of one are renormalized silently (quantised 8-bit weights are
// off by up to ~1e-2 / 255 per influence); further off, a warning says how many vertices.
constexpr double kWeightSumTolerance = 2e-3;
// |det| below this fraction of the product of the column lengths: a singular bind matrix.
constexpr double kSingularTolerance = 1e-6;
constexpr std::uint64_t kMaxVertices = 1u << 24;

const std::vector<int> kFloat{TINYGLTF_COMPONENT_TYPE_FLOAT};
const std::vector<int> kWeightTypes{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
const std::vector<int> kJointTypes{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
const std::vector<int> kIndexTypes{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT};

double column_length(const Mat3& m, int c) { return std::sqrt(m[0][c] * m[0][c] + m[1][c] * m[1][c] + m[2][c] * m[2][c]); }

double det(const Mat3& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Mat3 inverse(const Mat3& m) {
  const double d = det(m);
  Mat3 r;
  r[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / d;
  r[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / d;
  r[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / d;
  r[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / d;
  r[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / d;
  r[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / d;
  r[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / d;
  r[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / d;
  r[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / d;
  return r;
}

AffineMap inverse(const AffineMap& a) {
  const Mat3 li = inverse(a.linear);
  return {li, -(li * a.translation)};
}

AffineMap to_map(const Affine& a) { return {a.linear, a.translation}; }

// The node's world transform from the rest TRS of it and its ancestors.
AffineMap node_world(const Mapping& map, int node) {
  Affine w = to_affine(map.rest[std::size_t(node)]);
  for (int p = map.node_parent[std::size_t(node)]; p >= 0; p = map.node_parent[std::size_t(p)]) w = to_affine(map.rest[std::size_t(p)]) * w;
  return to_map(w);
}

// Inverse bind matrices per skin slot, checked: finite (the decoder), affine, invertible.
Result<std::vector<AffineMap>> inverse_binds(const tinygltf::Model& m, const tinygltf::Skin& skin, const std::string& sname,
                                             const Fail& fail) {
  std::vector<AffineMap> out(skin.joints.size());
  if (skin.inverseBindMatrices < 0) return out;  // the spec's default: identities
  const std::string what = sname + " inverseBindMatrices";
  auto d = decode_accessor(m, skin.inverseBindMatrices, TINYGLTF_TYPE_MAT4, kFloat, false, what, fail);
  if (!d) return d.status();
  if (d->count < skin.joints.size())
    return fail(what + ": accessor " + str(skin.inverseBindMatrices) + " is too short", str(std::uint64_t(skin.joints.size())) + " matrices (one per joint)",
                str(std::uint64_t(d->count)));
  for (std::size_t k = 0; k < skin.joints.size(); ++k) {
    const double* c = &d->values[k * 16];  // column-major
    const std::string at = what + ": accessor " + str(skin.inverseBindMatrices) + " matrix " + str(std::uint64_t(k));
    if (std::fabs(c[3]) + std::fabs(c[7]) + std::fabs(c[11]) > 1e-6 || std::fabs(c[15] - 1) > 1e-6)
      return fail(at + " is not affine", "last row 0 0 0 1", str(c[3]) + " " + str(c[7]) + " " + str(c[11]) + " " + str(c[15]));
    AffineMap a;
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) a.linear[r][col] = c[col * 4 + r];
    a.translation = {c[12], c[13], c[14]};
    const double lengths = column_length(a.linear, 0) * column_length(a.linear, 1) * column_length(a.linear, 2);
    if (!(std::fabs(det(a.linear)) > kSingularTolerance * lengths))
      return fail(at + " is singular", "an invertible matrix", "determinant " + str(det(a.linear)));
    out[k] = a;
  }
  return out;
}

// One vertex's influences before reduction.
struct Influence {
  int joint;
  double weight;
};

struct WeightReport {
  std::size_t over_four = 0, off_sum = 0, all_zero = 0;
};

// Reads JOINTS_n / WEIGHTS_n sets into per-vertex influence lists (skin slots).
Status read_influences(const tinygltf::Model& m, const tinygltf::Primitive& prim, const std::string& pname, std::size_t vertices,
                       std::size_t skin_joints, const Fail& fail, std::vector<std::vector<Influence>>* out) {
  out->assign(vertices, {});
  for (int set = 0;; ++set) {
    const std::string jn = "JOINTS_" + str(set), wn = "WEIGHTS_" + str(set);
    const auto ji = prim.attributes.find(jn), wi = prim.attributes.find(wn);
    if (ji == prim.attributes.end() && wi == prim.attributes.end()) {
      if (set == 0) return fail(pname + " has no JOINTS_0/WEIGHTS_0", "skinning attributes on a skinned mesh", "none");
      return Status::ok();
    }
    if (ji == prim.attributes.end() || wi == prim.attributes.end())
      return fail(pname + " has " + (ji == prim.attributes.end() ? wn + " without " + jn : jn + " without " + wn), "both", "one");
    auto joints = decode_accessor(m, ji->second, TINYGLTF_TYPE_VEC4, kJointTypes, false, pname + " " + jn, fail);
    if (!joints) return joints.status();
    auto weights = decode_accessor(m, wi->second, TINYGLTF_TYPE_VEC4, kWeightTypes, true, pname + " " + wn, fail);
    if (!weights) return weights.status();
    for (const auto& [dec, name, index] : {std::tuple{&*joints, jn, ji->second}, std::tuple{&*weights, wn, wi->second}})
      if (dec->count != vertices)
        return fail(pname + " " + name + ": accessor " + str(index) + (dec->count < vertices ? " is too short" : " is too long"),
                    str(std::uint64_t(vertices)) + " elements (the POSITION count)", str(std::uint64_t(dec->count)));
    for (std::size_t v = 0; v < vertices; ++v)
      for (int c = 0; c < 4; ++c) {
        const double w = weights->values[v * 4 + std::size_t(c)];
        const double j = joints->values[v * 4 + std::size_t(c)];
        if (w < 0)
          return fail(pname + " " + wn + ": accessor " + str(wi->second) + " vertex " + str(std::uint64_t(v)) + " has a negative weight",
                      "weights >= 0", str(w));
        if (w == 0) continue;  // the joint of a zero weight is irrelevant (exporters leave 0 there)
        if (j >= double(skin_joints))
          return fail(pname + " " + jn + ": accessor " + str(ji->second) + " vertex " + str(std::uint64_t(v)) + " names joint " + str(j),
                      "an index below " + str(std::uint64_t(skin_joints)) + " (the skin's joint count)", str(j));
        (*out)[v].push_back({int(j), w});
      }
  }
}

// Four largest influences, renormalized, as skeleton joints.
void reduce(std::vector<Influence> in, const std::vector<int>& skeleton_of_slot, std::uint16_t* joints, float* weights,
            WeightReport* report) {
  // The same joint listed twice counts once, with the weights added.
  std::sort(in.begin(), in.end(), [](const Influence& a, const Influence& b) { return a.joint < b.joint; });
  std::vector<Influence> merged;
  for (const Influence& i : in) {
    if (!merged.empty() && merged.back().joint == i.joint) merged.back().weight += i.weight;
    else merged.push_back(i);
  }
  std::stable_sort(merged.begin(), merged.end(), [](const Influence& a, const Influence& b) { return a.weight > b.weight; });
  double total = 0;
  for (const Influence& i : merged) total += i.weight;
  if (merged.size() > std::size_t(kMaxInfluences)) {
    ++report->over_four;
    merged.resize(kMaxInfluences);
  }
  double kept = 0;
  for (const Influence& i : merged) kept += i.weight;
  if (!(kept > 0)) {
    ++report->all_zero;
    joints[0] = 0;  // the skeleton's root
    weights[0] = 1;
    for (int c = 1; c < kMaxInfluences; ++c) joints[c] = 0, weights[c] = 0;
    return;
  }
  if (std::fabs(total - 1) > kWeightSumTolerance) ++report->off_sum;
  for (int c = 0; c < kMaxInfluences; ++c) {
    const bool has = std::size_t(c) < merged.size();
    joints[c] = has ? std::uint16_t(skeleton_of_slot[std::size_t(merged[std::size_t(c)].joint)]) : 0;
    weights[c] = has ? float(merged[std::size_t(c)].weight / kept) : 0.0f;
  }
}

void compute_normals(MeshPrimitive* p) {
  std::vector<Vec3> n(std::size_t(p->vertex_count()));
  auto pos = [&](std::uint32_t i) { return Vec3{p->positions[i * 3], p->positions[i * 3 + 1], p->positions[i * 3 + 2]}; };
  for (std::size_t t = 0; t + 2 < p->indices.size(); t += 3) {
    const std::uint32_t a = p->indices[t], b = p->indices[t + 1], c = p->indices[t + 2];
    const Vec3 face = cross(pos(b) - pos(a), pos(c) - pos(a));  // area-weighted
    n[a] += face, n[b] += face, n[c] += face;
  }
  p->normals.resize(p->positions.size());
  for (std::size_t v = 0; v < n.size(); ++v) {
    const Vec3 u = length(n[v]) > 0 ? normalize(n[v]) : Vec3{0, 1, 0};
    p->normals[v * 3] = float(u.x), p->normals[v * 3 + 1] = float(u.y), p->normals[v * 3 + 2] = float(u.z);
  }
}

Result<std::vector<float>> floats(const tinygltf::Model& m, int accessor, int type, const std::vector<int>& allowed, bool normalized,
                                  std::size_t vertices, const std::string& what, const Fail& fail) {
  auto d = decode_accessor(m, accessor, type, allowed, normalized, what, fail);
  if (!d) return d.status();
  if (d->count != vertices)
    return fail(what + ": accessor " + str(accessor) + (d->count < vertices ? " is too short" : " is too long"),
                str(std::uint64_t(vertices)) + " elements (the POSITION count)", str(std::uint64_t(d->count)));
  return std::vector<float>(d->values.begin(), d->values.end());
}

struct Context {
  const tinygltf::Model& m;
  const std::string& file;
  const Fail& fail;
  bool from_memory;
  std::uint64_t max_file_bytes;
  std::vector<std::string>* warnings;
  SkinnedMesh* mesh;
  std::map<int, int> texture_of_image;  // image index -> mesh texture (-1: could not decode)
};

// The encoded bytes of image `index`: its bufferView, data URI or external file.
Result<std::vector<unsigned char>> image_bytes(Context& cx, int index, const std::string& what) {
  const tinygltf::Image& img = cx.m.images[std::size_t(index)];
  if (img.bufferView >= 0) {
    auto v = view_bytes(cx.m, img.bufferView, what, cx.fail);
    if (!v) return v.status();
    return std::vector<unsigned char>(v->begin(), v->end());
  }
  if (!img.image.empty()) return img.image;  // a data URI, kept by the loader
  if (img.uri.empty() || cx.from_memory) return cx.fail(what + " has no data", "a bufferView, data URI or file", "none");
  const std::filesystem::path file = std::filesystem::path(cx.file).parent_path() / img.uri;
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) return cx.fail(what + ": cannot open '" + img.uri + "'", "a readable image file", ec.message());
  if (size > cx.max_file_bytes) return cx.fail(what + " is too large", "at most " + str(cx.max_file_bytes) + " bytes", str(size) + " bytes");
  std::vector<unsigned char> bytes(size);
  std::ifstream in(file, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    return cx.fail(what + ": cannot read '" + img.uri + "'", str(size) + " bytes", "a read error");
  return bytes;
}

// The mesh texture of material texture `texture_index`, decoding its image once; -1 with a
// warning when it cannot be used (the material's factor colours the primitive then).
int base_colour_texture(Context& cx, int texture_index, const std::string& mname) {
  const std::string what = mname + " base colour texture " + str(texture_index);
  if (texture_index < 0 || std::size_t(texture_index) >= cx.m.textures.size()) {
    cx.warnings->push_back(cx.file + ": " + what + " does not exist; the base colour factor is used");
    return -1;
  }
  const int source = cx.m.textures[std::size_t(texture_index)].source;
  if (source < 0 || std::size_t(source) >= cx.m.images.size()) {
    cx.warnings->push_back(cx.file + ": " + what + " names no image (" + str(source) + "); the base colour factor is used");
    return -1;
  }
  if (auto it = cx.texture_of_image.find(source); it != cx.texture_of_image.end()) return it->second;
  int& slot = cx.texture_of_image[source];
  slot = -1;
  const std::string iname = "image " + str(source);
  auto bytes = image_bytes(cx, source, iname);
  Result<DecodedImage> image = bytes ? decode_image(*bytes, cx.file + ": " + iname) : Result<DecodedImage>(bytes.status());
  if (!image) {
    cx.warnings->push_back(image.message() + "; the base colour factor is used");
    return -1;
  }
  cx.mesh->textures.push_back({image->width, image->height, std::move(image->rgba)});
  slot = int(cx.mesh->textures.size()) - 1;
  return slot;
}

Status read_primitive(Context& cx, int mesh_index, int prim_index, const std::vector<int>& skeleton_of_slot, std::size_t skin_joints) {
  const tinygltf::Mesh& mesh = cx.m.meshes[std::size_t(mesh_index)];
  const tinygltf::Primitive& prim = mesh.primitives[std::size_t(prim_index)];
  MeshPrimitive p;
  p.name = "mesh " + str(mesh_index) + (mesh.name.empty() ? "" : " '" + mesh.name + "'") + " primitive " + str(prim_index);
  const Fail& fail = cx.fail;
  if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES) {
    cx.warnings->push_back(cx.file + ": " + p.name + " has mode " + str(prim.mode) + "; only triangles (4) are drawn, skipped");
    return Status::ok();
  }
  const auto pos = prim.attributes.find("POSITION");
  if (pos == prim.attributes.end()) return fail(p.name + " has no POSITION", "a POSITION accessor", "none");
  auto positions = decode_accessor(cx.m, pos->second, TINYGLTF_TYPE_VEC3, kFloat, false, p.name + " POSITION", fail);
  if (!positions) return positions.status();
  const std::size_t n = positions->count;
  if (n > kMaxVertices) return fail(p.name + " has too many vertices", "at most " + str(kMaxVertices), str(std::uint64_t(n)));
  p.positions.assign(positions->values.begin(), positions->values.end());
  if (const auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
    auto normals = floats(cx.m, it->second, TINYGLTF_TYPE_VEC3, kFloat, false, n, p.name + " NORMAL", fail);
    if (!normals) return normals.status();
    p.normals = std::move(*normals);
  }

  // Material: base colour factor and texture.
  int tex_coord = 0;
  if (prim.material >= 0) {
    if (std::size_t(prim.material) >= cx.m.materials.size())
      return fail(p.name + ": material index out of range", "0.." + str(std::uint64_t(cx.m.materials.size())) + " (exclusive)", str(prim.material));
    const tinygltf::Material& mat = cx.m.materials[std::size_t(prim.material)];
    const std::string mname = "material " + str(prim.material);
    const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4)
      for (int c = 0; c < 4; ++c) p.base_colour[std::size_t(c)] = float(std::clamp(std::isfinite(f[std::size_t(c)]) ? f[std::size_t(c)] : 1.0, 0.0, 1.0));
    p.double_sided = mat.doubleSided;
    if (mat.pbrMetallicRoughness.baseColorTexture.index >= 0) {
      p.texture = base_colour_texture(cx, mat.pbrMetallicRoughness.baseColorTexture.index, mname);
      tex_coord = mat.pbrMetallicRoughness.baseColorTexture.texCoord;
    }
  }
  if (p.texture >= 0) {
    const std::string uv_name = "TEXCOORD_" + str(tex_coord);
    const auto it = prim.attributes.find(uv_name);
    if (it == prim.attributes.end()) {
      cx.warnings->push_back(cx.file + ": " + p.name + " has a texture but no " + uv_name + "; the base colour factor is used");
      p.texture = -1;
    } else {
      auto uvs = floats(cx.m, it->second, TINYGLTF_TYPE_VEC2, kWeightTypes, true, n, p.name + " " + uv_name, fail);
      if (!uvs) return uvs.status();
      p.uvs = std::move(*uvs);
    }
  }

  // Triangles.
  if (prim.indices >= 0) {
    auto idx = decode_accessor(cx.m, prim.indices, TINYGLTF_TYPE_SCALAR, kIndexTypes, false, p.name + " indices", fail);
    if (!idx) return idx.status();
    p.indices.reserve(idx->count);
    for (std::size_t i = 0; i < idx->count; ++i) {
      const double v = idx->values[i];
      if (v >= double(n))
        return fail(p.name + " indices: accessor " + str(prim.indices) + " element " + str(std::uint64_t(i)) + " is out of range",
                    "< " + str(std::uint64_t(n)) + " (the vertex count)", str(v));
      p.indices.push_back(std::uint32_t(v));
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) p.indices.push_back(std::uint32_t(i));
  }
  if (p.indices.size() % 3 != 0) {
    cx.warnings->push_back(cx.file + ": " + p.name + " has " + str(std::uint64_t(p.indices.size())) +
                           " indices, not a multiple of 3; the last partial triangle is dropped");
    p.indices.resize(p.indices.size() / 3 * 3);
  }
  if (p.normals.empty()) compute_normals(&p);

  // Skinning influences.
  std::vector<std::vector<Influence>> influences;
  if (Status s = read_influences(cx.m, prim, p.name, n, skin_joints, fail, &influences); !s) return s;
  p.joints.resize(n * kMaxInfluences);
  p.weights.resize(n * kMaxInfluences);
  WeightReport report;
  for (std::size_t v = 0; v < n; ++v)
    reduce(std::move(influences[v]), skeleton_of_slot, &p.joints[v * kMaxInfluences], &p.weights[v * kMaxInfluences], &report);
  if (report.over_four)
    cx.warnings->push_back(cx.file + ": " + p.name + ": " + str(std::uint64_t(report.over_four)) +
                           " vertices have more than 4 joint influences; the 4 largest are kept and renormalized");
  if (report.off_sum)
    cx.warnings->push_back(cx.file + ": " + p.name + ": weights of " + str(std::uint64_t(report.off_sum)) +
                           " vertices do not sum to 1; normalized");
  if (report.all_zero)
    cx.warnings->push_back(cx.file + ": " + p.name + ": " + str(std::uint64_t(report.all_zero)) +
                           " vertices have no non-zero weight; bound to the root joint '" + cx.mesh->joint_names[0] + "'");
  if (!prim.targets.empty())
    cx.warnings->push_back(cx.file + ": " + p.name + " has morph targets; drawn without them");
  cx.mesh->primitives.push_back(std::move(p));
  return Status::ok();
}

Result<SkinnedMesh> read_mesh(const std::string& path, const std::span<const unsigned char>* bytes, const GltfReadOptions& opt) {
  const Fail fail{path};
  std::vector<std::string> warnings;
  auto model = load_model(path, bytes, opt, true, &warnings);
  if (!model) return model.status();
  const tinygltf::Model& m = *model;
  auto map = map_skin(m, opt, path, &warnings);
  if (!map) return map.status();
  const tinygltf::Skin& skin = m.skins[std::size_t(opt.skin)];
  const std::string sname = "skin " + str(opt.skin);

  SkinnedMesh mesh;
  mesh.source = path;
  mesh.joint_names = map->names;
  const std::size_t J = map->joints.size();
  // Our skeleton's rest pose in world space (rotation and position, no scale) ...
  std::vector<Vec3> local_t(J), world_t(J);
  std::vector<Quat> local_r(J), world_r(J);
  std::vector<double> scale(J, 1.0);
  bool lost_scale = false;
  evaluate_pose(*map, map->rest, local_t.data(), local_r.data(), scale, &lost_scale);
  for (std::size_t j = 0; j < J; ++j) {
    const int parent = map->joints[j].parent;
    world_r[j] = parent < 0 ? local_r[j] : normalize(world_r[std::size_t(parent)] * local_r[j]);
    world_t[j] = parent < 0 ? local_t[j] : world_t[std::size_t(parent)] + rotate(world_r[std::size_t(parent)], local_t[j]);
  }
  // ... against glTF's world matrix of the same node: the difference is the scale (and any
  // non-uniform remainder) that the bind must carry, so skinning reproduces the file at rest.
  auto ibm = inverse_binds(m, skin, sname, fail);
  if (!ibm) return ibm.status();
  mesh.bind.assign(J, AffineMap{});
  std::vector<int> skeleton_of_slot(skin.joints.size(), 0);
  for (std::size_t k = 0; k < skin.joints.size(); ++k) {
    const int node = skin.joints[k];
    const int j = map->joint_of_node[std::size_t(node)];
    skeleton_of_slot[k] = j;
    const AffineMap ours{to_matrix(world_r[std::size_t(j)]), world_t[std::size_t(j)]};
    const AffineMap correction = inverse(ours) * node_world(*map, node);
    mesh.bind[std::size_t(j)] = correction * (*ibm)[k];
  }

  Context cx{m, path, fail, bytes != nullptr, opt.max_file_bytes, &warnings, &mesh, {}};
  for (std::size_t node = 0; node < m.nodes.size(); ++node) {
    const tinygltf::Node& nd = m.nodes[node];
    if (nd.mesh < 0) continue;
    if (std::size_t(nd.mesh) >= m.meshes.size())
      return fail("node " + str(std::uint64_t(node)) + ": mesh index out of range", "0.." + str(std::uint64_t(m.meshes.size())) + " (exclusive)", str(nd.mesh));
    if (nd.skin != opt.skin) {
      warnings.push_back(path + ": node " + str(std::uint64_t(node)) + " has mesh " + str(nd.mesh) +
                         (nd.skin < 0 ? " without a skin" : " on skin " + str(nd.skin)) + "; not drawn");
      continue;
    }
    for (std::size_t p = 0; p < m.meshes[std::size_t(nd.mesh)].primitives.size(); ++p)
      if (Status s = read_primitive(cx, nd.mesh, int(p), skeleton_of_slot, skin.joints.size()); !s) return s;
  }
  if (mesh.primitives.empty()) return fail("no skinned mesh to draw", "a node with a mesh and " + sname, "none");
  Result<SkinnedMesh> result(std::move(mesh));
  result.warnings = std::move(warnings);
  return result;
}

Result<SkinnedMesh> escaped(Result<SkinnedMesh> r) {
  if (!r) return Status::error(escape_for_message(r.message()));
  for (std::string& w : r.warnings) w = escape_for_message(w);
  return r;
}

}  // namespace

Result<SkinnedMesh> read_gltf_mesh(const std::string& path, const GltfReadOptions& options) {
  return escaped(read_mesh(path, nullptr, options));
}

Result<SkinnedMesh> read_gltf_mesh_bytes(std::span<const unsigned char> bytes, const std::string& name, const GltfReadOptions& options) {
  return escaped(read_mesh(name, &bytes, options));
}

}  // namespace p2m::engine

// Building blocks of the glTF writer: transforms, appended accessors, animations, serialisation.
#include "engine/gltf_build.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include "engine/atomic_file.h"
#include "engine/kinematics.h"

namespace p2m::engine::gltf_build {

Affine operator*(const Affine& a, const Affine& b) { return {a.linear * b.linear, a.linear * b.translation + a.translation}; }

Affine inverse(const Affine& a) {
  const auto& m = a.linear;
  const double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1], c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2],
               c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
  Mat3 inv;
  inv[0][0] = c00 / det;
  inv[1][0] = c01 / det;
  inv[2][0] = c02 / det;
  inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
  return {inv, -(inv * a.translation)};
}

Affine node_affine(const tinygltf::Node& n) {
  Affine x;
  if (n.matrix.size() == 16) {  // column-major
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) x.linear[r][c] = n.matrix[size_t(c * 4 + r)];
    x.translation = {n.matrix[12], n.matrix[13], n.matrix[14]};
    return x;
  }
  Quat q;
  if (n.rotation.size() == 4) q = normalize(Quat{n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]});
  x.linear = to_matrix(q);
  if (n.scale.size() == 3)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) x.linear[r][c] *= n.scale[size_t(c)];
  if (n.translation.size() == 3) x.translation = {n.translation[0], n.translation[1], n.translation[2]};
  return x;
}


double rest_extent(const Skeleton& sk) {
  const WorldPose rest = world_pose(sk, Motion::rest_pose(sk), 0);
  Vec3 lo = rest.positions[0], hi = lo;
  for (const Vec3& p : rest.positions)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  return std::max(length(hi - lo), 1e-9);
}

int add_view(tinygltf::Model* model, const void* bytes, size_t size, int target) {
  if (model->buffers.empty()) model->buffers.emplace_back();
  std::vector<unsigned char>& data = model->buffers[0].data;
  data.resize((data.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), p, p + size);
  model->bufferViews.push_back(view);
  return int(model->bufferViews.size()) - 1;
}

int add_float_accessor(tinygltf::Model* model, const std::vector<float>& values, int type, bool bounds, int target) {
  const int comps = tinygltf::GetNumComponentsInType(uint32_t(type));
  tinygltf::Accessor acc;
  acc.bufferView = add_view(model, values.data(), values.size() * sizeof(float), target);
  acc.byteOffset = 0;
  acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  acc.type = type;
  acc.count = values.size() / size_t(comps);
  if (bounds) {
    acc.minValues.assign(size_t(comps), std::numeric_limits<double>::infinity());
    acc.maxValues.assign(size_t(comps), -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < values.size(); ++i) {
      const size_t c = i % size_t(comps);
      acc.minValues[c] = std::min(acc.minValues[c], double(values[i]));
      acc.maxValues[c] = std::max(acc.maxValues[c], double(values[i]));
    }
  }
  model->accessors.push_back(acc);
  return int(model->accessors.size()) - 1;
}

namespace {

int add_sampler(tinygltf::Animation* anim, int input, int output) {
  tinygltf::AnimationSampler s;
  s.input = input;
  s.output = output;
  s.interpolation = "LINEAR";
  anim->samplers.push_back(s);
  return int(anim->samplers.size()) - 1;
}

void add_channel(tinygltf::Animation* anim, int sampler, int node, const char* path) {
  tinygltf::AnimationChannel c;
  c.sampler = sampler;
  c.target_node = node;
  c.target_path = path;
  anim->channels.push_back(c);
}

}  // namespace

void add_animation(tinygltf::Model* model, const std::string& name, double frame_time_s, int frames,
                   const std::vector<NodeTrack>& tracks) {
  tinygltf::Animation anim;
  anim.name = name;
  std::vector<float> times(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) times[size_t(f)] = float(f * frame_time_s);
  const int input = add_float_accessor(model, times, TINYGLTF_TYPE_SCALAR, true);
  for (const NodeTrack& tr : tracks) {
    std::vector<float> q;
    q.reserve(size_t(frames) * 4);
    Quat prev;
    for (int f = 0; f < frames; ++f) {
      Quat r = normalize(tr.rotations[size_t(f)]);
      if (f > 0 && dot(r, prev) < 0) r = {-r.w, -r.x, -r.y, -r.z};
      prev = r;
      q.insert(q.end(), {float(r.x), float(r.y), float(r.z), float(r.w)});  // glTF order x y z w
    }
    add_channel(&anim, add_sampler(&anim, input, add_float_accessor(model, q, TINYGLTF_TYPE_VEC4, false)), tr.node,
                "rotation");
    if (tr.hold_scale) {
      std::vector<float> sc;
      for (int f = 0; f < frames; ++f) sc.insert(sc.end(), {float(tr.scale.x), float(tr.scale.y), float(tr.scale.z)});
      add_channel(&anim, add_sampler(&anim, input, add_float_accessor(model, sc, TINYGLTF_TYPE_VEC3, false)), tr.node,
                  "scale");
    }
    if (tr.translations.empty()) continue;
    std::vector<float> t;
    t.reserve(size_t(frames) * 3);
    for (const Vec3& v : tr.translations) t.insert(t.end(), {float(v.x), float(v.y), float(v.z)});
    add_channel(&anim, add_sampler(&anim, input, add_float_accessor(model, t, TINYGLTF_TYPE_VEC3, false)), tr.node,
                "translation");
  }
  model->animations.push_back(std::move(anim));
}

bool is_gltf_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".glb" || ext == ".gltf";
}

Status write_model(const std::string& path, const tinygltf::Model& model) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".glb" && ext != ".gltf")
    return Status::error(format_error(path, 0, "unsupported output type", "a .glb or .gltf file"));
  tinygltf::Model out = model;
  // One buffer, no uri: the GLB's BIN chunk, or a data URI in the JSON.
  for (tinygltf::Buffer& b : out.buffers) b.uri.clear();
  tinygltf::TinyGLTF gltf;
  std::ostringstream bytes;
  if (!gltf.WriteGltfSceneToStream(&out, bytes, ext == ".gltf", ext == ".glb"))
    return Status::error(format_error(path, 0, "cannot serialise the glTF model"));
  return write_file_atomically(path, bytes.str());
}

}  // namespace p2m::engine::gltf_build

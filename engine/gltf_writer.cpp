// glTF writer, asset case: the asset a skeleton came from, re-serialised with the clip added as an
// animation of its joint nodes. engine/gltf_proxy.cpp builds the character for skeletons without one.
#include "engine/gltf_writer.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "engine/gltf_build.h"
#include "engine/gltf_reader.h"
#include "engine/kinematics.h"

namespace p2m::engine {
namespace {

using gltf_build::Affine;

// The clip must be on the skeleton the asset's skin gives: same names, parents and rest pose.
Status check_same_skeleton(const Skeleton& asset, const Skeleton& clip, const std::string& asset_path) {
  auto names = [](const Skeleton& s) {
    std::string out;
    for (int j = 0; j < s.joint_count() && j < 6; ++j) out += (j ? ", " : "") + s.name(j);
    return out + (s.joint_count() > 6 ? ", ..." : "");
  };
  const std::string what = "the asset's skin joints differ from the clip's (the model's target) skeleton";
  if (asset.joint_count() != clip.joint_count())
    return Status::error(format_error(asset_path, 0, what, std::to_string(clip.joint_count()) + " joints (" + names(clip) + ")",
                                      std::to_string(asset.joint_count()) + " (" + names(asset) + ")"));
  const double tol = 1e-6 * gltf_build::rest_extent(clip);
  for (int j = 0; j < clip.joint_count(); ++j) {
    if (asset.name(j) != clip.name(j) || asset.parent(j) != clip.parent(j))
      return Status::error(format_error(asset_path, 0, what + " at joint " + std::to_string(j),
                                        "'" + clip.name(j) + "' (parent " + std::to_string(clip.parent(j)) + ")",
                                        "'" + asset.name(j) + "' (parent " + std::to_string(asset.parent(j)) + ")"));
    if (length(asset.rest_offset(j) - clip.rest_offset(j)) > tol ||
        std::fabs(dot(asset.rest_rotation(j), clip.rest_rotation(j))) < 1 - 1e-9)
      return Status::error(format_error(asset_path, 0, what + ": joint '" + clip.name(j) + "' has another rest pose",
                                        "the same rest offset and rotation", "a different one"));
  }
  return Status::ok();
}

// Keeps the raw bytes of data-URI images (tinygltf decodes the URI, we do not decode the image).
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                      int size, void*) {
  image->image.assign(bytes, bytes + size);
  return true;
}

Result<tinygltf::Model> load_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::error(format_error(path, 0, "cannot read the asset", "a readable file"));
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_image_bytes, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::string base = std::filesystem::path(path).parent_path().string();
  const bool glb = bytes.size() >= 4 && std::equal(bytes.begin(), bytes.begin() + 4, "glTF");
  const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base)
                      : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                   unsigned(bytes.size()), base);
  if (!ok) return Status::error(format_error(path, 0, "tinygltf could not parse the asset", "valid glTF 2.0"));
  return model;
}

// All buffers become buffer 0 (a GLB has one BIN chunk), views moved by their buffer's new offset.
void merge_buffers(tinygltf::Model* m) {
  if (m->buffers.size() <= 1) return;
  std::vector<size_t> offset(m->buffers.size(), 0);
  std::vector<unsigned char> all;
  for (size_t b = 0; b < m->buffers.size(); ++b) {
    all.resize((all.size() + 15) / 16 * 16, 0);
    offset[b] = all.size();
    all.insert(all.end(), m->buffers[b].data.begin(), m->buffers[b].data.end());
  }
  for (tinygltf::BufferView& v : m->bufferViews) {
    v.byteOffset += offset[size_t(v.buffer)];
    v.buffer = 0;
  }
  m->buffers.resize(1);
  m->buffers[0].data = std::move(all);
}

std::string percent_decoded(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) && std::isxdigit(uint8_t(uri[i + 2]))) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// Every image into buffer 0, so the output stands alone wherever it is written.
Status embed_images(tinygltf::Model* m, const std::string& asset_path) {
  const std::filesystem::path base = std::filesystem::path(asset_path).parent_path();
  for (size_t i = 0; i < m->images.size(); ++i) {
    tinygltf::Image& im = m->images[i];
    if (im.bufferView >= 0) continue;
    std::vector<unsigned char> bytes = std::move(im.image);
    if (bytes.empty() && !im.uri.empty()) {
      const std::filesystem::path file = base / percent_decoded(im.uri);
      std::ifstream in(file, std::ios::binary);
      if (in) bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      if (bytes.empty())
        return Status::error(format_error(asset_path, 0, "image " + std::to_string(i) + " cannot be read",
                                          "a readable file", "'" + file.string() + "'"));
      std::string ext = file.extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      im.mimeType = ext == ".png" ? "image/png" : ext == ".jpg" || ext == ".jpeg" ? "image/jpeg"
                  : ext == ".webp" ? "image/webp" : ext == ".ktx2" ? "image/ktx2" : im.mimeType;
    }
    if (bytes.empty()) continue;  // neither bytes nor a file: left as the asset had it
    im.bufferView = gltf_build::add_view(m, bytes.data(), bytes.size());
    im.uri.clear();
    im.image.clear();
    im.width = im.height = -1;
  }
  return Status::ok();
}

// Extensions known to name no accessor or bufferView of their own: with any other one in use the
// dropped animations' data stays in the file (unused but harmless) rather than risk a dangling index.
bool safe_to_compact(const tinygltf::Model& m) {
  for (const std::string& e : m.extensionsUsed)
    if (e.rfind("KHR_materials_", 0) != 0 && e != "KHR_texture_transform" && e != "KHR_texture_basisu" &&
        e != "EXT_texture_webp" && e != "KHR_lights_punctual" && e != "KHR_mesh_quantization")
      return false;
  return true;
}

// --replace-animations: the asset's animations go, and with them the accessors, views and bytes
// only they used (the validator reports each leftover as an unused object).
void drop_animations(tinygltf::Model* m) {
  std::vector<bool> used_acc(m->accessors.size(), false);
  auto use = [&](int a) {
    if (a >= 0 && size_t(a) < used_acc.size()) used_acc[size_t(a)] = true;
  };
  std::set<int> animation_data;
  for (const tinygltf::Animation& a : m->animations)
    for (const tinygltf::AnimationSampler& s : a.samplers) animation_data.insert({s.input, s.output});
  m->animations.clear();
  if (!safe_to_compact(*m)) return;
  for (const tinygltf::Mesh& mesh : m->meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      use(p.indices);
      for (const auto& [name, a] : p.attributes) use(a);
      for (const auto& target : p.targets)
        for (const auto& [name, a] : target) use(a);
    }
  for (const tinygltf::Skin& skin : m->skins) use(skin.inverseBindMatrices);
  for (size_t i = 0; i < used_acc.size(); ++i) used_acc[i] = used_acc[i] || !animation_data.count(int(i));

  std::vector<int> acc_index(m->accessors.size(), -1);
  std::vector<tinygltf::Accessor> accessors;
  for (size_t i = 0; i < m->accessors.size(); ++i)
    if (used_acc[i]) acc_index[i] = int(accessors.size()), accessors.push_back(m->accessors[i]);
  m->accessors = std::move(accessors);
  auto remap = [&](int& a) {
    if (a >= 0) a = acc_index[size_t(a)];
  };
  for (tinygltf::Mesh& mesh : m->meshes)
    for (tinygltf::Primitive& p : mesh.primitives) {
      remap(p.indices);
      for (auto& [name, a] : p.attributes) remap(a);
      for (auto& target : p.targets)
        for (auto& [name, a] : target) remap(a);
    }
  for (tinygltf::Skin& skin : m->skins) remap(skin.inverseBindMatrices);

  std::vector<bool> used_view(m->bufferViews.size(), false);
  auto use_view = [&](int v) {
    if (v >= 0 && size_t(v) < used_view.size()) used_view[size_t(v)] = true;
  };
  for (const tinygltf::Accessor& a : m->accessors) {
    use_view(a.bufferView);
    if (a.sparse.isSparse) use_view(a.sparse.indices.bufferView), use_view(a.sparse.values.bufferView);
  }
  for (const tinygltf::Image& im : m->images) use_view(im.bufferView);
  std::vector<int> view_index(m->bufferViews.size(), -1);
  std::vector<tinygltf::BufferView> views;
  std::vector<unsigned char> bytes;
  for (size_t v = 0; v < m->bufferViews.size(); ++v) {
    if (!used_view[v]) continue;
    tinygltf::BufferView bv = m->bufferViews[v];
    bytes.resize((bytes.size() + 3) / 4 * 4, 0);  // every component type stays aligned to its size
    const auto& src = m->buffers[size_t(bv.buffer)].data;
    bytes.insert(bytes.end(), src.begin() + long(bv.byteOffset), src.begin() + long(bv.byteOffset + bv.byteLength));
    bv.byteOffset = bytes.size() - bv.byteLength;
    bv.buffer = 0;
    view_index[v] = int(views.size());
    views.push_back(bv);
  }
  m->bufferViews = std::move(views);
  m->buffers.resize(1);
  m->buffers[0].data = std::move(bytes);
  for (tinygltf::Accessor& a : m->accessors) {
    if (a.bufferView >= 0) a.bufferView = view_index[size_t(a.bufferView)];
    if (a.sparse.isSparse) {
      a.sparse.indices.bufferView = view_index[size_t(a.sparse.indices.bufferView)];
      a.sparse.values.bufferView = view_index[size_t(a.sparse.values.bufferView)];
    }
  }
  for (tinygltf::Image& im : m->images)
    if (im.bufferView >= 0) im.bufferView = view_index[size_t(im.bufferView)];
}

std::string unique_animation_name(const tinygltf::Model& m, const std::string& wanted) {
  std::set<std::string> used;
  for (const tinygltf::Animation& a : m.animations) used.insert(a.name);
  std::string name = wanted;
  for (int k = 2; used.count(name); ++k) name = wanted + " " + std::to_string(k);
  return name;
}

// Node TRS per frame for every joint node: the clip's world pose of each joint, expressed in its
// parent node's frame (non-joint nodes at rest). A joint's world scale stays its rest scale.
std::vector<gltf_build::NodeTrack> joint_tracks(const tinygltf::Model& m, const std::vector<int>& joint_nodes,
                                                const Clip& clip, const std::vector<tinygltf::Animation>& kept_animations) {
  const size_t nn = m.nodes.size();
  std::vector<int> parent(nn, -1), joint_of(nn, -1);
  for (size_t i = 0; i < nn; ++i)
    for (int c : m.nodes[i].children) parent[size_t(c)] = int(i);
  for (size_t j = 0; j < joint_nodes.size(); ++j)
    if (joint_nodes[j] >= 0) joint_of[size_t(joint_nodes[j])] = int(j);
  std::vector<int> order;  // parents first
  for (size_t i = 0; i < nn; ++i)
    if (parent[i] < 0) order.push_back(int(i));
  for (size_t k = 0; k < order.size(); ++k)
    for (int c : m.nodes[size_t(order[k])].children) order.push_back(c);

  std::vector<Affine> rest_local(nn), rest_world(nn), world(nn);
  for (int n : order) {
    rest_local[size_t(n)] = gltf_build::node_affine(m.nodes[size_t(n)]);
    rest_world[size_t(n)] = parent[size_t(n)] < 0 ? rest_local[size_t(n)] : rest_world[size_t(parent[size_t(n)])] * rest_local[size_t(n)];
  }
  const Skeleton& sk = clip.skeleton;
  const WorldPose rest = world_pose(sk, Motion::rest_pose(sk), 0);
  const int frames = clip.motion.frame_count();
  std::vector<gltf_build::NodeTrack> tracks;
  std::vector<int> track_of(nn, -1);
  for (int n : order)
    if (joint_of[size_t(n)] >= 0) {
      track_of[size_t(n)] = int(tracks.size());
      tracks.push_back({n, std::vector<Quat>(size_t(frames)), std::vector<Vec3>(size_t(frames))});
    }
  for (int f = 0; f < frames; ++f) {
    const WorldPose w = world_pose(sk, clip.motion, f);
    for (int n : order) {
      const int p = parent[size_t(n)], j = joint_of[size_t(n)];
      const Affine parent_world = p < 0 ? Affine{} : world[size_t(p)];
      if (j < 0) {
        world[size_t(n)] = parent_world * rest_local[size_t(n)];
        continue;
      }
      // The joint's rotation away from its rest, applied to its rest world frame (scale included).
      const Mat3 turn = to_matrix(normalize(w.rotations[size_t(j)] * conjugate(rest.rotations[size_t(j)])));
      world[size_t(n)] = {turn * rest_world[size_t(n)].linear, w.positions[size_t(j)]};
      const Affine local = gltf_build::inverse(parent_world) * world[size_t(n)];
      Vec3 scale;
      gltf_build::NodeTrack& tr = tracks[size_t(track_of[size_t(n)])];
      decompose_rotation_scale(local.linear, &tr.rotations[size_t(f)], &scale);
      tr.translations[size_t(f)] = local.translation;
    }
  }
  // Translation keys only where they leave the node's rest translation, or where an animation the
  // asset keeps moves them: Blender and game engines keep the last animation's value of a channel the
  // next one does not key, so the asset's Walk would leave its hip offset in our clip. Likewise scale.
  std::set<std::pair<int, std::string>> animated;
  for (const tinygltf::Animation& a : kept_animations)
    for (const tinygltf::AnimationChannel& c : a.channels) animated.insert({c.target_node, c.target_path});
  const double tol = 1e-6 * gltf_build::rest_extent(sk);
  for (gltf_build::NodeTrack& tr : tracks) {
    const Vec3 rest_t = rest_local[size_t(tr.node)].translation;
    bool moves = animated.count({tr.node, "translation"}) != 0;
    for (const Vec3& t : tr.translations) moves = moves || length(t - rest_t) > tol;
    if (!moves) tr.translations.clear();
    if (animated.count({tr.node, "scale"})) {
      const auto& s = m.nodes[size_t(tr.node)].scale;
      tr.hold_scale = true;
      if (s.size() == 3) tr.scale = {s[0], s[1], s[2]};
    }
  }
  return tracks;
}

// An animated node must use TRS, not a matrix (glTF 2.0, 5.25).
void matrix_to_trs(tinygltf::Node* n) {
  if (n->matrix.size() != 16) return;
  const Affine a = gltf_build::node_affine(*n);
  Quat r;
  Vec3 s;
  decompose_rotation_scale(a.linear, &r, &s);
  n->matrix.clear();
  n->translation = {a.translation.x, a.translation.y, a.translation.z};
  n->rotation = {r.x, r.y, r.z, r.w};
  n->scale = {s.x, s.y, s.z};
}

}  // namespace

Status write_gltf_on_asset(const std::string& out_path, const std::string& asset_path, const Clip& clip,
                           const GltfWriteOptions& options, int skin) {
  if (!gltf_build::is_gltf_path(out_path))
    return Status::error(format_error(out_path, 0, "unsupported output type", "a .glb or .gltf file"));
  if (clip.motion.frame_count() < 1 || clip.motion.joint_count() != clip.skeleton.joint_count())
    return Status::error(format_error(out_path, 0, "nothing to write", "a clip with frames", "an empty clip"));
  // Our reader checks every index and byte range of the asset and gives the skeleton it maps to.
  GltfReadOptions ro;
  ro.skin = skin;
  auto asset = read_gltf_file(asset_path, ro);
  if (!asset) return asset.status();
  if (Status s = check_same_skeleton(asset->skeleton, clip.skeleton, asset_path); !s) return s;
  auto model = load_model(asset_path);
  if (!model) return model.status();
  merge_buffers(&*model);
  if (Status s = embed_images(&*model, asset_path); !s) return s;
  for (int node : asset->joint_nodes)
    if (node >= 0) matrix_to_trs(&model->nodes[size_t(node)]);
  if (options.replace_animations) drop_animations(&*model);
  const std::vector<gltf_build::NodeTrack> tracks = joint_tracks(*model, asset->joint_nodes, clip, model->animations);
  const std::string name = unique_animation_name(*model, options.animation_name.empty() ? clip.name : options.animation_name);
  gltf_build::add_animation(&*model, name, clip.motion.frame_time_s(), clip.motion.frame_count(), tracks);
  // Ours first: viewers (Blender's importer, three.js, model-viewer) and `p2m render` play animation 0,
  // and a user who exports a retarget onto the Fox expects to see it, not the Fox's own Survey.
  std::rotate(model->animations.begin(), model->animations.end() - 1, model->animations.end());
  return gltf_build::write_model(out_path, *model);
}

}  // namespace p2m::engine

// glTF/GLB reader: size checks on the raw bytes, tinygltf for the JSON, then our own checks of
// every index and byte range we touch, a skin -> Skeleton mapping and animation resampling.
#include "engine/gltf_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unordered_set>

#include "engine/gltf_detail.h"
#include "engine/text_escape.h"

namespace p2m::engine {
namespace gltf_detail {

// JSON larger than this is not a skeleton file; nlohmann would happily build a huge DOM.
constexpr std::uint64_t kMaxJsonBytes = 64u << 20;
// Resampled output is frames x joints transforms; cap it so a bogus key time can't exhaust memory.
constexpr std::uint64_t kMaxSamples = 1u << 24;
// Scales whose axes differ by less than this (relative) count as uniform: exporters write 1.0000001.
constexpr double kUniformScaleTolerance = 1e-4;

std::string str(std::uint64_t v) { return std::to_string(v); }
std::string str(int v) { return std::to_string(v); }
std::string str(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

Status Fail::operator()(const std::string& what, const std::string& expected, const std::string& found) const {
  // Names, strings and tinygltf's messages come from the file: never print its raw bytes.
  return Status::error(escape_for_message(format_error(file, 0, what, expected, found)));
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::uint32_t read_u32_le(const unsigned char* p) {
  return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[3]) << 24);
}

// ---------------------------------------------------------------------------------------------
// Raw bytes: existence, size cap, GLB container consistency. All before tinygltf sees anything.

Status check_glb_container(std::span<const unsigned char> bytes, const Fail& fail) {
  const std::uint64_t size = bytes.size();
  if (size < 12) return fail("truncated GLB header", "at least 12 bytes", str(size) + " bytes");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0) {
    std::string found;
    for (int i = 0; i < 4; ++i) found += (bytes[i] >= 32 && bytes[i] < 127) ? char(bytes[i]) : '?';
    return fail("not a GLB file (bad magic)", "'glTF'", "'" + found + "'");
  }
  const std::uint32_t version = read_u32_le(&bytes[4]), length = read_u32_le(&bytes[8]);
  if (version != 2) return fail("unsupported GLB version", "2", str(std::uint64_t(version)));
  if (length != size) return fail("GLB header length differs from the file size", str(size) + " bytes", str(std::uint64_t(length)));
  std::uint64_t at = 12;
  for (int chunk = 0; at < size; ++chunk) {
    if (size - at < 8)
      return fail("truncated GLB chunk " + str(chunk) + " header", "8 bytes", str(size - at) + " bytes");
    const std::uint32_t chunk_length = read_u32_le(&bytes[at]), chunk_type = read_u32_le(&bytes[at + 4]);
    at += 8;
    if (chunk_length > size - at)
      return fail("GLB chunk " + str(chunk) + " runs past the end of the file", "at most " + str(size - at) + " bytes",
                  str(std::uint64_t(chunk_length)));
    if (chunk == 0) {
      if (chunk_type != 0x4E4F534Au) return fail("first GLB chunk is not JSON", "type 0x4E4F534A", "another chunk type");
      if (chunk_length > kMaxJsonBytes)
        return fail("GLB JSON chunk is absurdly large", "at most " + str(kMaxJsonBytes) + " bytes", str(std::uint64_t(chunk_length)));
    }
    at += chunk_length;
  }
  if (at == 12) return fail("truncated GLB: no JSON chunk", "a JSON chunk after the header", "nothing");
  return Status::ok();
}

Result<std::vector<unsigned char>> read_file_bytes(const std::string& path, const GltfReadOptions& opt) {
  const Fail fail{path};
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return fail("cannot open file", "an existing file", "no such file");
  if (!std::filesystem::is_regular_file(status)) return fail("not a regular file", "a file", "a directory or device");
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return fail("cannot read the file size", "a readable file", ec.message());
  if (size > opt.max_file_bytes)
    return fail("file is too large", "at most " + str(std::uint64_t(opt.max_file_bytes)) + " bytes", str(size) + " bytes");
  std::vector<unsigned char> bytes(size);
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    return fail("cannot read the file", str(size) + " bytes", "a read error");
  return bytes;
}

// Size caps and the GLB container; says whether the bytes are GLB.
Result<bool> check_bytes(const std::string& path, std::span<const unsigned char> bytes, const GltfReadOptions& opt) {
  const Fail fail{path};
  const std::uint64_t size = bytes.size();
  if (size > opt.max_file_bytes)
    return fail("file is too large", "at most " + str(std::uint64_t(opt.max_file_bytes)) + " bytes", str(size) + " bytes");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  // The extension decides, but a binary file named .gltf is still recognised by its magic.
  const bool is_glb = ext == ".glb" || (size >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0);
  if (is_glb) {
    if (Status s = check_glb_container(bytes, fail); !s) return s;
  } else if (size > kMaxJsonBytes) {
    return fail("glTF JSON is absurdly large", "at most " + str(kMaxJsonBytes) + " bytes", str(size) + " bytes");
  }
  return is_glb;
}

// ---------------------------------------------------------------------------------------------
// tinygltf with our file callbacks: external buffers obey the same cap (or are refused when
// reading from memory), images are never decoded here.

struct FsLimits {
  std::size_t max_file_bytes;
  bool allow_external;
};

bool read_capped_file(std::vector<unsigned char>* out, std::string* err, const std::string& filepath, void* user) {
  const auto* limits = static_cast<const FsLimits*>(user);
  if (!limits->allow_external) {
    if (err) *err += "external file '" + filepath + "' not read (the glTF came from memory)";
    return false;
  }
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(filepath, ec);
  if (ec) {
    if (err) *err += "cannot open external file '" + filepath + "'";
    return false;
  }
  if (size > limits->max_file_bytes) {
    if (err) *err += "external file '" + filepath + "' is too large (" + str(size) + " bytes)";
    return false;
  }
  return tinygltf::ReadWholeFile(out, err, filepath, nullptr);
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is disabled";
  return false;
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;  // textures are irrelevant to skeletons; keep the bytes undecoded
}

// Keeps the encoded bytes of data-URI images. tinygltf hands bufferView images over without
// checking the view against its buffer, so those bytes are not touched here: the mesh reader
// reads them through view_bytes.
bool keep_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes, int size,
                void*) {
  if (image->bufferView < 0 && bytes && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

Result<tinygltf::Model> parse_model(const std::string& path, std::span<const unsigned char> bytes, bool is_glb,
                                    const GltfReadOptions& opt, bool keep_images, bool allow_external,
                                    std::vector<std::string>* warnings) {
  FsLimits limits{opt.max_file_bytes, allow_external};
  tinygltf::TinyGLTF loader;
  tinygltf::FsCallbacks fs{&tinygltf::FileExists, &tinygltf::ExpandFilePath, &read_capped_file, &refuse_write, &limits};
  loader.SetFsCallbacks(fs);
  loader.SetImageLoader(keep_images ? &keep_image : &skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  const bool ok = is_glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                      unsigned(bytes.size()), base_dir);
  if (!warn.empty()) warnings->push_back(escape_for_message(path + ": tinygltf: " + one_line(warn)));
  if (!ok) return Fail{path}("tinygltf could not parse the file", "valid glTF 2.0", "'" + one_line(err) + "'");
  return model;
}

Result<tinygltf::Model> load_model(const std::string& path, const std::span<const unsigned char>* given,
                                   const GltfReadOptions& opt, bool keep_images, std::vector<std::string>* warnings) {
  std::vector<unsigned char> owned;
  std::span<const unsigned char> bytes;
  if (given) {
    bytes = *given;
  } else {
    auto read = read_file_bytes(path, opt);
    if (!read) return read.status();
    owned = std::move(*read);
    bytes = owned;
  }
  auto is_glb = check_bytes(path, bytes, opt);
  if (!is_glb) return is_glb.status();
  return parse_model(path, bytes, *is_glb, opt, keep_images, given == nullptr, warnings);
}

Result<std::span<const unsigned char>> view_bytes(const tinygltf::Model& m, int view_index, const std::string& what,
                                                  const Fail& fail) {
  if (view_index < 0 || std::size_t(view_index) >= m.bufferViews.size())
    return fail(what + ": bufferView index out of range", "0.." + str(std::uint64_t(m.bufferViews.size())) + " (exclusive)",
                str(view_index));
  const tinygltf::BufferView& bv = m.bufferViews[std::size_t(view_index)];
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= m.buffers.size())
    return fail(what + ": bufferView " + str(view_index) + " names a missing buffer",
                "0.." + str(std::uint64_t(m.buffers.size())) + " (exclusive)", str(bv.buffer));
  const std::vector<unsigned char>& data = m.buffers[std::size_t(bv.buffer)].data;
  if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
    return fail(what + ": bufferView " + str(view_index) + " runs past the end of buffer " + str(bv.buffer),
                "at most " + str(std::uint64_t(data.size())) + " bytes",
                str(std::uint64_t(bv.byteOffset)) + " + " + str(std::uint64_t(bv.byteLength)));
  return std::span<const unsigned char>(data.data() + bv.byteOffset, bv.byteLength);
}

// ---------------------------------------------------------------------------------------------
// Accessors: tinygltf 2.7 does not bound-check them, so every byte range is checked here.

double read_component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {  // FLOAT; other types are rejected before decoding
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// The bytes of `count` elements of `elem_bytes` starting at `offset` in buffer view `view_index`,
// or an error naming `what`.
Result<const unsigned char*> view_range(const tinygltf::Model& m, int view_index, std::uint64_t offset,
                                        std::uint64_t count, std::uint64_t elem_bytes, bool tight,
                                        std::uint64_t* stride, const std::string& what, const Fail& fail) {
  if (view_index < 0 || std::size_t(view_index) >= m.bufferViews.size())
    return fail(what + ": bufferView index out of range", "0.." + str(std::uint64_t(m.bufferViews.size())) + " (exclusive)",
                str(view_index));
  const tinygltf::BufferView& bv = m.bufferViews[std::size_t(view_index)];
  const std::string vname = what + ": bufferView " + str(view_index);
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= m.buffers.size())
    return fail(vname + " names a missing buffer", "0.." + str(std::uint64_t(m.buffers.size())) + " (exclusive)", str(bv.buffer));
  const std::uint64_t buffer_bytes = m.buffers[std::size_t(bv.buffer)].data.size();
  if (bv.byteOffset > buffer_bytes || bv.byteLength > buffer_bytes - bv.byteOffset)
    return fail(vname + " runs past the end of buffer " + str(bv.buffer), "at most " + str(buffer_bytes) + " bytes",
                str(std::uint64_t(bv.byteOffset)) + " + " + str(std::uint64_t(bv.byteLength)));
  // Sparse data is tightly packed whatever the view says; otherwise a zero stride means packed.
  *stride = (bv.byteStride && !tight) ? bv.byteStride : elem_bytes;
  if (*stride < elem_bytes) return fail(vname + " has a byteStride smaller than one element", ">= " + str(elem_bytes), str(*stride));
  // offset + (count - 1) * stride + elem_bytes <= byteLength, written so that nothing can wrap.
  const std::uint64_t length = bv.byteLength;
  if (offset > length || elem_bytes > length - offset ||
      (count > 1 && *stride > (length - offset - elem_bytes) / (count - 1)))
    return fail(what + " runs past the end of bufferView " + str(view_index), "at most " + str(length) + " bytes",
                str(count) + " elements of " + str(elem_bytes) + " bytes, stride " + str(*stride) + ", at offset " + str(offset));
  return m.buffers[std::size_t(bv.buffer)].data.data() + bv.byteOffset + offset;
}

// Decodes accessor `index` (expected `type`, component types from `allowed`) into doubles.
// Integer components are decoded as normalized when the accessor says so or `force_normalized`.
Result<Decoded> decode_accessor(const tinygltf::Model& m, int index, int type, const std::vector<int>& allowed,
                                bool force_normalized, const std::string& what, const Fail& fail) {
  if (index < 0 || std::size_t(index) >= m.accessors.size())
    return fail(what + ": accessor index out of range", "0.." + str(std::uint64_t(m.accessors.size())) + " (exclusive)", str(index));
  const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
  const std::string aname = what + ": accessor " + str(index);
  if (a.type != type)
    return fail(aname + " has the wrong type", type == TINYGLTF_TYPE_SCALAR ? "SCALAR" : type == TINYGLTF_TYPE_MAT4 ? "MAT4" : "VEC" + str(type),
                "type code " + str(a.type));
  if (std::find(allowed.begin(), allowed.end(), a.componentType) == allowed.end())
    return fail(aname + " has an unsupported componentType", "one of the types the spec allows here", str(a.componentType));
  if (a.count < 1 || a.count > (std::uint64_t(1) << 32))
    return fail(aname + " has an absurd count", "1.." + str(std::uint64_t(1) << 32), str(std::uint64_t(a.count)));
  Decoded d;
  d.components = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
  d.count = a.count;
  const std::uint64_t comp_bytes = std::uint64_t(tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType)));
  const std::uint64_t elem_bytes = comp_bytes * std::uint64_t(d.components);
  const bool normalized = a.normalized || (force_normalized && a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT);
  if (a.bufferView >= 0) {
    // Checked before the allocation: the bytes must exist, so count is bounded by the file size.
    std::uint64_t stride = 0;
    auto base = view_range(m, a.bufferView, a.byteOffset, a.count, elem_bytes, false, &stride, aname, fail);
    if (!base) return base.status();
    d.values.resize(a.count * std::size_t(d.components));
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < d.components; ++c)
        d.values[i * std::size_t(d.components) + std::size_t(c)] =
            read_component(*base + i * stride + std::uint64_t(c) * comp_bytes, a.componentType, normalized);
  } else if (!a.sparse.isSparse) {
    return fail(aname + " has neither a bufferView nor sparse values", "a bufferView", "none");
  } else {
    // All zeros until the sparse values land; count is still bounded by the sparse data below.
    if (a.count > kMaxSamples) return fail(aname + " has an absurd count without data", "at most " + str(kMaxSamples), str(std::uint64_t(a.count)));
    d.values.assign(a.count * std::size_t(d.components), 0.0);
  }
  if (a.sparse.isSparse) {
    const auto& sp = a.sparse;
    if (sp.count < 1 || std::uint64_t(sp.count) > a.count)
      return fail(aname + " has a bad sparse count", "1.." + str(std::uint64_t(a.count)), str(sp.count));
    const int ic = sp.indices.componentType;
    if (ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      return fail(aname + " has bad sparse index type", "UNSIGNED_BYTE/SHORT/INT", str(ic));
    if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
      return fail(aname + " has a negative sparse byteOffset", ">= 0", str(std::min(sp.indices.byteOffset, sp.values.byteOffset)));
    const std::uint64_t ib = std::uint64_t(tinygltf::GetComponentSizeInBytes(std::uint32_t(ic)));
    std::uint64_t istride = 0, vstride = 0;
    auto idx = view_range(m, sp.indices.bufferView, std::uint64_t(sp.indices.byteOffset), std::uint64_t(sp.count), ib,
                          true, &istride, aname + " sparse indices", fail);
    if (!idx) return idx.status();
    auto val = view_range(m, sp.values.bufferView, std::uint64_t(sp.values.byteOffset), std::uint64_t(sp.count), elem_bytes,
                          true, &vstride, aname + " sparse values", fail);
    if (!val) return val.status();
    for (int k = 0; k < sp.count; ++k) {
      const double at = read_component(*idx + std::uint64_t(k) * ib, ic, false);
      if (at >= double(a.count))
        return fail(aname + " sparse index " + str(k) + " is out of range", "< " + str(std::uint64_t(a.count)), str(at));
      for (int c = 0; c < d.components; ++c)
        d.values[std::size_t(at) * std::size_t(d.components) + std::size_t(c)] =
            read_component(*val + (std::uint64_t(k) * std::uint64_t(d.components) + std::uint64_t(c)) * comp_bytes,
                           a.componentType, normalized);
    }
  }
  for (std::size_t i = 0; i < d.values.size(); ++i)
    if (!std::isfinite(d.values[i]))
      return fail(aname + " element " + str(std::uint64_t(i / std::size_t(d.components))) + " is not finite", "finite numbers",
                  str(d.values[i]));
  return d;
}

// ---------------------------------------------------------------------------------------------
// Transforms. glTF composes T * R * S per node; our skeleton has no scale, so uniform scale is
// carried separately and multiplied into descendants' translations.

Affine operator*(const Affine& a, const Affine& b) { return {a.linear * b.linear, a.linear * b.translation + a.translation}; }

Affine to_affine(const Trs& x) {
  Mat3 m = to_matrix(x.r);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] *= x.s[c];
  return {m, x.t};
}

// One number for a scale vector; `uniform` says whether that loses anything.
double uniform_scale(Vec3 s, bool* uniform) {
  const double ax = std::fabs(s.x), ay = std::fabs(s.y), az = std::fabs(s.z);
  const double lo = std::min({ax, ay, az}), hi = std::max({ax, ay, az});
  *uniform = hi <= lo * (1 + kUniformScaleTolerance) && s.x > 0 && s.y > 0 && s.z > 0;
  return std::cbrt(ax * ay * az);
}

Result<Trs> node_rest_trs(const tinygltf::Node& n, int index, const Fail& fail, std::vector<std::string>* warnings,
                          const std::string& file) {
  const std::string nname = "node " + str(index);
  auto check = [&](const std::vector<double>& v, std::size_t want, const char* field) -> Status {
    if (!v.empty() && v.size() != want)
      return fail(nname + " has a bad " + field, str(std::uint64_t(want)) + " numbers", str(std::uint64_t(v.size())));
    for (double x : v)
      if (!std::isfinite(x)) return fail(nname + " has a non-finite " + field, "finite numbers", str(x));
    return Status::ok();
  };
  if (Status s = check(n.translation, 3, "translation"); !s) return s;
  if (Status s = check(n.rotation, 4, "rotation"); !s) return s;
  if (Status s = check(n.scale, 3, "scale"); !s) return s;
  if (Status s = check(n.matrix, 16, "matrix"); !s) return s;
  Trs x;
  if (!n.matrix.empty()) {
    const auto& m = n.matrix;  // column-major
    if (std::fabs(m[3]) + std::fabs(m[7]) + std::fabs(m[11]) > 1e-9 || std::fabs(m[15] - 1) > 1e-9)
      return fail(nname + " matrix is not affine", "last row 0 0 0 1", str(m[3]) + " " + str(m[7]) + " " + str(m[11]) + " " + str(m[15]));
    Mat3 a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a[r][c] = m[std::size_t(c * 4 + r)];
    decompose_rotation_scale(a, &x.r, &x.s);
    x.t = {m[12], m[13], m[14]};
    if (!n.translation.empty() || !n.rotation.empty() || !n.scale.empty())
      warnings->push_back(file + ": " + nname + " has both a matrix and TRS; the matrix is used");
    return x;
  }
  if (!n.translation.empty()) x.t = {n.translation[0], n.translation[1], n.translation[2]};
  if (!n.rotation.empty()) {
    const Quat q{n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]};  // glTF stores x y z w
    if (!(dot(q, q) > 1e-12)) return fail(nname + " has a zero rotation quaternion", "a unit quaternion", "0 0 0 0");
    x.r = normalize(q);
  }
  if (!n.scale.empty()) x.s = {n.scale[0], n.scale[1], n.scale[2]};
  return x;
}

// ---------------------------------------------------------------------------------------------
// Skeleton mapping.

// Evaluates the skeleton's local pose from per-node TRS (only joint nodes are read).
void evaluate_pose(const Mapping& map, const std::vector<Trs>& node_trs, Vec3* translations, Quat* rotations,
                   std::vector<double>& accumulated_scale, bool* lost_scale) {
  const std::size_t n = map.joints.size();
  for (std::size_t j = 0; j < n; ++j) {
    const JointMap& jm = map.joints[j];
    if (jm.node < 0) {
      translations[j] = {};
      rotations[j] = {};
      accumulated_scale[j] = 1;
      continue;
    }
    const Trs& x = node_trs[std::size_t(jm.node)];
    bool uniform = true;
    double sigma = uniform_scale(x.s, &uniform);
    if (!uniform) *lost_scale = true;
    Vec3 t = x.t;
    Quat r = x.r;
    if (!jm.between.empty()) {
      // Few joints have these (usually just the root), so the product is formed per pose.
      Affine prefix;
      for (int b : jm.between) prefix = prefix * to_affine(node_trs[std::size_t(b)]);
      Quat prefix_rotation;
      Vec3 prefix_scale;
      decompose_rotation_scale(prefix.linear, &prefix_rotation, &prefix_scale);
      t = prefix.linear * t + prefix.translation;
      r = prefix_rotation * r;
      sigma *= uniform_scale(prefix_scale, &uniform);
      if (!uniform) *lost_scale = true;
    }
    const double parent_scale = jm.parent >= 0 ? accumulated_scale[std::size_t(jm.parent)] : 1.0;
    translations[j] = t * parent_scale;
    rotations[j] = normalize(r);
    accumulated_scale[j] = parent_scale * sigma;
  }
}

Result<Mapping> map_skin(const tinygltf::Model& m, const GltfReadOptions& opt, const std::string& file,
                         std::vector<std::string>* warnings) {
  const Fail fail{file};
  if (m.skins.empty()) return fail("file has no skin", "at least 1 skin", "0 skins");
  if (opt.skin < 0 || std::size_t(opt.skin) >= m.skins.size())
    return fail("skin index out of range", "0.." + str(std::uint64_t(m.skins.size())) + " (exclusive)", str(opt.skin));
  const tinygltf::Skin& skin = m.skins[std::size_t(opt.skin)];
  const std::string sname = "skin " + str(opt.skin);
  const std::size_t node_count = m.nodes.size();
  if (skin.joints.empty()) return fail(sname + " has no joints", "at least 1 joint", "0");
  if (skin.joints.size() > std::size_t(kMaxJoints))
    return fail(sname + " has too many joints", "at most " + str(kMaxJoints), str(std::uint64_t(skin.joints.size())));

  // Node hierarchy: every child index valid, one parent per node, no cycles.
  std::vector<int> parent(node_count, -1);
  for (std::size_t i = 0; i < node_count; ++i)
    for (int c : m.nodes[i].children) {
      if (c < 0 || std::size_t(c) >= node_count)
        return fail("node " + str(std::uint64_t(i)) + " has a child index out of range", "0.." + str(std::uint64_t(node_count)) + " (exclusive)", str(c));
      if (parent[std::size_t(c)] != -1)
        return fail("node " + str(c) + " has two parents", "one parent", "nodes " + str(parent[std::size_t(c)]) + " and " + str(std::uint64_t(i)));
      parent[std::size_t(c)] = int(i);
    }
  for (std::size_t i = 0; i < node_count; ++i) {
    int p = parent[i];
    for (std::size_t steps = 0; p >= 0; ++steps, p = parent[std::size_t(p)])
      if (steps > node_count) return fail("node " + str(std::uint64_t(i)) + " is in a cycle of children", "a tree", "a cycle");
  }

  Mapping map;
  map.node_parent = parent;
  map.joint_of_node.assign(node_count, -1);
  map.folded_node.assign(node_count, false);
  map.rest.resize(node_count);
  for (std::size_t i = 0; i < node_count; ++i) {
    auto trs = node_rest_trs(m.nodes[i], int(i), fail, warnings, file);
    if (!trs) return trs.status();
    map.rest[i] = *trs;
  }

  std::vector<int> skin_slot(node_count, -1);  // node -> position in skin.joints
  for (std::size_t k = 0; k < skin.joints.size(); ++k) {
    const int node = skin.joints[k];
    if (node < 0 || std::size_t(node) >= node_count)
      return fail(sname + " joint " + str(std::uint64_t(k)) + " names a missing node", "0.." + str(std::uint64_t(node_count)) + " (exclusive)", str(node));
    if (skin_slot[std::size_t(node)] != -1) return fail(sname + " lists node " + str(node) + " twice", "each joint once", "a repeat");
    skin_slot[std::size_t(node)] = int(k);
  }

  // Nearest joint ancestor of every skin joint, and the non-joint nodes on the way.
  const std::size_t jn = skin.joints.size();
  std::vector<int> joint_parent_slot(jn, -1);
  std::vector<std::vector<int>> between(jn);  // nodes from the joint's parent side down to the joint
  std::vector<int> roots;
  for (std::size_t k = 0; k < jn; ++k) {
    int p = parent[std::size_t(skin.joints[k])];
    while (p >= 0 && skin_slot[std::size_t(p)] < 0) {
      between[k].push_back(p);
      p = parent[std::size_t(p)];
    }
    std::reverse(between[k].begin(), between[k].end());
    joint_parent_slot[k] = p >= 0 ? skin_slot[std::size_t(p)] : -1;
    if (p < 0) roots.push_back(int(k));
  }
  const bool synthetic_root = roots.size() > 1;
  if (synthetic_root)
    warnings->push_back(file + ": " + sname + " has " + str(std::uint64_t(roots.size())) +
                        " root joints; a synthetic root 'skin_root' at the origin joins them");

  // Parents first: depth-first from each root, children in skin order.
  std::vector<std::vector<int>> kids(jn);
  for (std::size_t k = 0; k < jn; ++k)
    if (joint_parent_slot[k] >= 0) kids[std::size_t(joint_parent_slot[k])].push_back(int(k));
  std::set<std::string> used;
  auto unique_name = [&](std::string base) {
    std::string nm = base;
    for (int suffix = 2; !used.insert(nm).second; ++suffix) nm = base + "_" + str(suffix);
    return nm;
  };
  if (synthetic_root) {
    map.joints.push_back(JointMap{});
    map.names.push_back(unique_name("skin_root"));
  }
  std::vector<int> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back(*it);
  std::vector<int> skel_of_slot(jn, -1);
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    const int node = skin.joints[std::size_t(k)];
    JointMap jm;
    jm.node = node;
    jm.parent = joint_parent_slot[std::size_t(k)] >= 0 ? skel_of_slot[std::size_t(joint_parent_slot[std::size_t(k)])]
                                                       : (synthetic_root ? 0 : -1);
    jm.between = between[std::size_t(k)];
    for (int b : jm.between) map.folded_node[std::size_t(b)] = true;
    skel_of_slot[std::size_t(k)] = int(map.joints.size());
    map.joint_of_node[std::size_t(node)] = int(map.joints.size());
    map.joints.push_back(jm);
    const std::string& given = m.nodes[std::size_t(node)].name;
    map.names.push_back(unique_name(given.empty() ? "joint_" + str(node) : given));
    const auto& ch = kids[std::size_t(k)];
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  for (std::size_t j = 0; j < map.joints.size(); ++j) {
    const int node = map.joints[j].node;
    if (node < 0) continue;
    bool uniform = true;
    uniform_scale(map.rest[std::size_t(node)].s, &uniform);
    for (int b : map.joints[j].between) {
      bool ancestor_uniform = true;
      uniform_scale(map.rest[std::size_t(b)].s, &ancestor_uniform);
      uniform = uniform && ancestor_uniform;  // a matrix node's scale was decomposed into .s
    }
    if (!uniform)
      warnings->push_back(file + ": joint '" + map.names[j] + "' (node " + str(node) +
                          ") or a non-joint ancestor has a non-uniform or negative scale; approximated by its geometric mean");
  }
  return map;
}

}  // namespace gltf_detail

namespace {
using namespace gltf_detail;

// ---------------------------------------------------------------------------------------------
// Animation sampling.

enum class Interp { Step, Linear, Cubic };
enum class Path { Translation, Rotation, Scale };

struct Track {
  int node = -1;
  Path path = Path::Translation;
  Interp interp = Interp::Linear;
  std::vector<double> times;
  Decoded out;
};

// Writes the track's value at time t (3 or 4 numbers) into v.
void sample(const Track& tr, double t, double* v) {
  const int nc = tr.out.components;
  const std::size_t n = tr.times.size();
  const std::size_t per_key = tr.interp == Interp::Cubic ? 3 : 1, mid = tr.interp == Interp::Cubic ? 1 : 0;
  auto value = [&](std::size_t key, std::size_t part, int c) {
    return tr.out.values[(key * per_key + part) * std::size_t(nc) + std::size_t(c)];
  };
  auto hold = [&](std::size_t key) {
    for (int c = 0; c < nc; ++c) v[c] = value(key, mid, c);
  };
  if (!(t > tr.times[0])) return hold(0);
  if (t >= tr.times[n - 1]) return hold(n - 1);
  const std::size_t k = std::size_t(std::upper_bound(tr.times.begin(), tr.times.end(), t) - tr.times.begin()) - 1;
  const double dt = tr.times[k + 1] - tr.times[k];  // > 0: times[k] <= t < times[k+1]
  const double u = (t - tr.times[k]) / dt;
  switch (tr.interp) {
    case Interp::Step: return hold(k);
    case Interp::Linear:
      if (tr.path == Path::Rotation) {
        const Quat a = normalize({value(k, 0, 3), value(k, 0, 0), value(k, 0, 1), value(k, 0, 2)});
        const Quat b = normalize({value(k + 1, 0, 3), value(k + 1, 0, 0), value(k + 1, 0, 1), value(k + 1, 0, 2)});
        const Quat q = slerp(a, b, u);
        v[0] = q.x, v[1] = q.y, v[2] = q.z, v[3] = q.w;
        return;
      }
      for (int c = 0; c < nc; ++c) v[c] = value(k, 0, c) + u * (value(k + 1, 0, c) - value(k, 0, c));
      return;
    case Interp::Cubic: {
      // Hermite basis; glTF tangents are per second, hence the factor dt. Layout per key:
      // in-tangent, value, out-tangent.
      const double u2 = u * u, u3 = u2 * u;
      const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
      for (int c = 0; c < nc; ++c)
        v[c] = h00 * value(k, 1, c) + h10 * dt * value(k, 2, c) + h01 * value(k + 1, 1, c) + h11 * dt * value(k + 1, 0, c);
      if (tr.path == Path::Rotation) {
        const Quat q = normalize({v[3], v[0], v[1], v[2]});
        v[0] = q.x, v[1] = q.y, v[2] = q.z, v[3] = q.w;
      }
      return;
    }
  }
}

Result<Clip> read_animation(const tinygltf::Model& m, int index, const Mapping& map, const Skeleton& skeleton,
                            const GltfReadOptions& opt, const std::string& file, std::vector<std::string>* warnings) {
  const Fail fail{file};
  const tinygltf::Animation& anim = m.animations[std::size_t(index)];
  const std::string clip_name = anim.name.empty() ? "animation_" + str(index) : anim.name;
  const std::string aname = "animation '" + clip_name + "'";
  const std::vector<int> kFloat{TINYGLTF_COMPONENT_TYPE_FLOAT};
  const std::vector<int> kRotationTypes{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
  std::vector<Track> tracks;
  std::set<std::pair<int, int>> seen_targets;
  double duration = 0;
  for (std::size_t ci = 0; ci < anim.channels.size(); ++ci) {
    const tinygltf::AnimationChannel& ch = anim.channels[ci];
    const std::string cname = aname + " channel " + str(std::uint64_t(ci));
    if (ch.sampler < 0 || std::size_t(ch.sampler) >= anim.samplers.size())
      return fail(cname + ": sampler index out of range", "0.." + str(std::uint64_t(anim.samplers.size())) + " (exclusive)", str(ch.sampler));
    if (ch.target_path == "weights") continue;  // morph targets do not move joints
    Track tr;
    if (ch.target_path == "translation") tr.path = Path::Translation;
    else if (ch.target_path == "rotation") tr.path = Path::Rotation;
    else if (ch.target_path == "scale") tr.path = Path::Scale;
    else {
      warnings->push_back(file + ": " + cname + " has unknown target path '" + ch.target_path + "'; ignored");
      continue;
    }
    if (ch.target_node < 0) {
      warnings->push_back(file + ": " + cname + " targets no node; ignored");
      continue;
    }
    if (std::size_t(ch.target_node) >= m.nodes.size())
      return fail(cname + ": target node out of range", "0.." + str(std::uint64_t(m.nodes.size())) + " (exclusive)", str(ch.target_node));
    // Meshes, cameras and other nodes outside the skeleton's ancestry do not move joints.
    if (map.joint_of_node[std::size_t(ch.target_node)] < 0 && !map.folded_node[std::size_t(ch.target_node)]) continue;
    tr.node = ch.target_node;
    if (!seen_targets.insert({tr.node, int(tr.path)}).second)
      warnings->push_back(file + ": " + cname + " animates node " + str(tr.node) + " " + ch.target_path + " again; the last channel wins");
    const tinygltf::AnimationSampler& s = anim.samplers[std::size_t(ch.sampler)];
    const std::string sname = cname + " (sampler " + str(ch.sampler) + ")";
    if (s.interpolation == "LINEAR" || s.interpolation.empty()) tr.interp = Interp::Linear;
    else if (s.interpolation == "STEP") tr.interp = Interp::Step;
    else if (s.interpolation == "CUBICSPLINE") tr.interp = Interp::Cubic;
    else return fail(sname + " has an unknown interpolation", "LINEAR, STEP or CUBICSPLINE", "'" + s.interpolation + "'");
    auto in = decode_accessor(m, s.input, TINYGLTF_TYPE_SCALAR, kFloat, false, sname + " input", fail);
    if (!in) return in.status();
    tr.times = std::move(in->values);
    for (std::size_t k = 1; k < tr.times.size(); ++k)
      if (tr.times[k] < tr.times[k - 1])
        return fail(sname + " input: key times decrease at key " + str(std::uint64_t(k)), "non-decreasing times",
                    str(tr.times[k - 1]) + " then " + str(tr.times[k]));
    const bool rot = tr.path == Path::Rotation;
    auto out = decode_accessor(m, s.output, rot ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, rot ? kRotationTypes : kFloat, rot,
                               sname + " output", fail);
    if (!out) return out.status();
    const std::uint64_t want = tr.times.size() * (tr.interp == Interp::Cubic ? 3u : 1u);
    if (out->count != want)
      return fail(sname + ": output count does not match the input count", str(want) + (tr.interp == Interp::Cubic ? " (3 per key)" : ""),
                  str(std::uint64_t(out->count)));
    tr.out = std::move(*out);
    duration = std::max(duration, tr.times.back());
    tracks.push_back(std::move(tr));
  }

  const double fps = opt.sample_fps;
  // Key times are float32: 39/30 s reads as 1.29999995 s, which is frame 39, not 38.99999857.
  const double frames_d = std::floor(duration * fps + 1e-3) + 1;
  const std::uint64_t joints = std::uint64_t(skeleton.joint_count());
  if (!(frames_d <= double(kMaxFrames)) || frames_d * double(joints) > double(kMaxSamples))
    return fail(aname + " is too long to resample", "at most " + str(std::min<std::uint64_t>(kMaxFrames, kMaxSamples / joints)) +
                " frames at " + str(fps) + " fps", str(frames_d) + " frames (" + str(duration) + " s)");
  const int frames = int(frames_d);

  MotionDesc md;
  md.frame_time_s = 1.0 / fps;
  md.frame_count = frames;
  md.joint_count = skeleton.joint_count();
  md.local_translations.resize(std::size_t(frames) * joints);
  md.local_rotations.resize(std::size_t(frames) * joints);
  std::vector<Trs> pose = map.rest;
  std::vector<double> scale(joints, 1.0);
  bool lost_scale = false;
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    for (const Track& tr : tracks) {
      double v[4] = {0, 0, 0, 1};
      sample(tr, t, v);
      Trs& x = pose[std::size_t(tr.node)];
      if (tr.path == Path::Translation) x.t = {v[0], v[1], v[2]};
      else if (tr.path == Path::Scale) x.s = {v[0], v[1], v[2]};
      else x.r = normalize({v[3], v[0], v[1], v[2]});
    }
    evaluate_pose(map, pose, &md.local_translations[std::size_t(f) * joints], &md.local_rotations[std::size_t(f) * joints], scale,
                  &lost_scale);
  }
  if (lost_scale)
    warnings->push_back(file + ": " + aname + " has non-uniform or negative scale; approximated by its geometric mean");
  auto motion = Motion::build(std::move(md), skeleton, file + ": " + aname);
  if (!motion) return motion.status();
  return Clip{file, clip_name, skeleton, std::move(*motion), UpAxis::Y};
}

Result<GltfAsset> read_gltf(const std::string& path, const std::span<const unsigned char>* bytes, const GltfReadOptions& opt) {
  const Fail fail{path};
  if (!(opt.sample_fps > 0) || !(opt.sample_fps <= 10000))
    return fail("bad sample rate", "0 < fps <= 10000", str(opt.sample_fps));
  std::vector<std::string> warnings;
  auto model = load_model(path, bytes, opt, false, &warnings);
  if (!model) return model.status();

  auto map = map_skin(*model, opt, path, &warnings);
  if (!map) return map.status();
  const std::size_t n = map->joints.size();
  SkeletonDesc sd;
  sd.names = map->names;
  sd.rest_offsets.resize(n);
  sd.rest_rotations.resize(n);
  sd.channels.assign(n, {});
  sd.end_site.assign(n, false);
  for (const JointMap& jm : map->joints) sd.parents.push_back(jm.parent);
  std::vector<double> scale(n, 1.0);
  bool lost_scale = false;
  evaluate_pose(*map, map->rest, sd.rest_offsets.data(), sd.rest_rotations.data(), scale, &lost_scale);
  auto skeleton = Skeleton::build(std::move(sd), path);
  if (!skeleton) return skeleton.status();

  GltfAsset asset;
  asset.skeleton = std::move(*skeleton);
  asset.rest_pose = Motion::rest_pose(asset.skeleton, 1.0 / opt.sample_fps);
  for (const JointMap& jm : map->joints) asset.joint_nodes.push_back(jm.node);
  for (std::size_t a = 0; a < model->animations.size(); ++a) {
    auto clip = read_animation(*model, int(a), *map, asset.skeleton, opt, path, &warnings);
    if (!clip) return clip.status();
    asset.animations.push_back(std::move(*clip));
  }
  Result<GltfAsset> result(std::move(asset));
  result.warnings = std::move(warnings);
  return result;
}

// Skeleton and motion checks quote joint and clip names, which come from the file.
Result<GltfAsset> escaped(Result<GltfAsset> r) {
  if (!r) return Status::error(escape_for_message(r.message()));
  for (std::string& w : r.warnings) w = escape_for_message(w);
  return r;
}

}  // namespace

Result<GltfAsset> read_gltf_file(const std::string& path, const GltfReadOptions& opt) {
  return escaped(read_gltf(path, nullptr, opt));
}

Result<GltfAsset> read_gltf_bytes(std::span<const unsigned char> bytes, const std::string& name, const GltfReadOptions& opt) {
  return escaped(read_gltf(name, &bytes, opt));
}

}  // namespace p2m::engine

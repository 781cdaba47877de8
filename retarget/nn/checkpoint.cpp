// The versioned parameter file format (little-endian):
//   "P2MNNPAR" u32 version u32 flags u32 count, per parameter {u32 name length, name, u32 rank, u32 dims},
//   u64 floats, values, [flags & 1: u64 adam steps, m, v], u64 FNV-1a of everything before it.
#include "retarget/nn/checkpoint.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

namespace p2m::nn {
namespace {

constexpr char kMagic[8] = {'P', '2', 'M', 'N', 'N', 'P', 'A', 'R'};
constexpr uint32_t kHasAdam = 1;
constexpr uint64_t kMaxFileBytes = uint64_t(1) << 32;

uint64_t fnv1a(const uint8_t* p, size_t n) {
  uint64_t h = 1469598103934665603ULL;
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

template <class T>
void put(std::vector<uint8_t>& out, T v) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.insert(out.end(), b, b + sizeof(T));
}

void put_floats(std::vector<uint8_t>& out, const float* p, int64_t n) {
  const uint8_t* b = reinterpret_cast<const uint8_t*>(p);
  out.insert(out.end(), b, b + sizeof(float) * n);
}

struct Reader {
  const std::vector<uint8_t>& buf;
  size_t pos = 0;
  bool take(void* dst, size_t n) {
    if (pos + n > buf.size()) return false;
    std::memcpy(dst, buf.data() + pos, n);
    pos += n;
    return true;
  }
  template <class T>
  bool get(T& v) {
    return take(&v, sizeof(T));
  }
};

std::string hex(uint64_t v) {
  char s[32];
  std::snprintf(s, sizeof s, "0x%016llx", static_cast<unsigned long long>(v));
  return s;
}

std::string shape_str(const std::vector<uint32_t>& d) {
  std::string s = "[";
  for (size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + std::to_string(d[i]);
  return s + "]";
}

}  // namespace

IoStatus IoStatus::error(const std::string& file, const std::string& what, const std::string& expected,
                         const std::string& found) {
  IoStatus s;
  s.ok = false;
  s.message = file + ": " + what;
  if (!expected.empty() || !found.empty()) s.message += "; expected " + expected + ", found " + found;
  return s;
}

IoStatus save_params(const ParamStore& store, const std::string& path, const Adam* adam) {
  std::vector<uint8_t> out;
  out.insert(out.end(), kMagic, kMagic + 8);
  put<uint32_t>(out, kCheckpointVersion);
  put<uint32_t>(out, adam ? kHasAdam : 0u);
  put<uint32_t>(out, static_cast<uint32_t>(store.params().size()));
  for (size_t i = 0; i < store.params().size(); ++i) {
    const std::string& name = store.names()[i];
    put<uint32_t>(out, static_cast<uint32_t>(name.size()));
    out.insert(out.end(), name.begin(), name.end());
    const Shape& s = store.params()[i].shape();
    put<uint32_t>(out, static_cast<uint32_t>(s.rank));
    for (int d = 0; d < s.rank; ++d) put<uint32_t>(out, static_cast<uint32_t>(s[d]));
  }
  put<uint64_t>(out, static_cast<uint64_t>(store.size()));
  put_floats(out, store.values(), store.size());
  if (adam) {
    auto& a = const_cast<Adam&>(*adam);
    std::vector<float> zeros;
    bool fresh = static_cast<int64_t>(a.m().size()) != store.size();
    if (fresh) zeros.assign(store.size(), 0.0f);
    put<uint64_t>(out, static_cast<uint64_t>(a.steps()));
    put_floats(out, fresh ? zeros.data() : a.m().data(), store.size());
    put_floats(out, fresh ? zeros.data() : a.v().data(), store.size());
  }
  put<uint64_t>(out, fnv1a(out.data(), out.size()));

  std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return IoStatus::error(path, "cannot open for writing (temporary file " + tmp + ")");
    f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      return IoStatus::error(path, "write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return IoStatus::error(path, "cannot rename the temporary file into place");
  }
  return IoStatus::success();
}

IoStatus load_params(ParamStore& store, const std::string& path, Adam* adam) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return IoStatus::error(path, "cannot open");
  std::streamoff len = f.tellg();
  if (len < 0 || static_cast<uint64_t>(len) > kMaxFileBytes)
    return IoStatus::error(path, "file size out of range", "at most " + std::to_string(kMaxFileBytes) + " bytes", std::to_string(len));
  std::vector<uint8_t> buf(static_cast<size_t>(len));
  f.seekg(0);
  f.read(reinterpret_cast<char*>(buf.data()), len);
  if (!f) return IoStatus::error(path, "read failed");

  const std::string truncated = "file ends early (truncated)";
  if (buf.size() < 8 + 4 + 8 || std::memcmp(buf.data(), kMagic, 8) != 0)
    return IoStatus::error(path, "not a p2m parameter file", "magic P2MNNPAR",
                           buf.size() < 8 ? std::to_string(buf.size()) + " bytes" : std::string(buf.begin(), buf.begin() + 8));
  Reader r{buf};
  r.pos = 8;
  uint32_t version = 0, flags = 0, count = 0;
  r.get(version);
  if (version != kCheckpointVersion)
    return IoStatus::error(path, "unsupported version", std::to_string(kCheckpointVersion), std::to_string(version));
  uint64_t stored_sum = 0;
  std::memcpy(&stored_sum, buf.data() + buf.size() - 8, 8);
  uint64_t actual_sum = fnv1a(buf.data(), buf.size() - 8);
  if (stored_sum != actual_sum) return IoStatus::error(path, "checksum mismatch (corrupt file)", hex(stored_sum), hex(actual_sum));
  if (!r.get(flags) || !r.get(count)) return IoStatus::error(path, truncated);
  if (count != store.params().size())
    return IoStatus::error(path, "parameter count differs", std::to_string(store.params().size()), std::to_string(count));
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t name_len = 0, rank = 0;
    if (!r.get(name_len) || name_len > buf.size()) return IoStatus::error(path, truncated);
    std::string name(name_len, '\0');
    if (!r.take(name.data(), name_len)) return IoStatus::error(path, truncated);
    if (name != store.names()[i])
      return IoStatus::error(path, "parameter " + std::to_string(i) + " name differs", store.names()[i], name);
    if (!r.get(rank) || rank > kMaxDims) return IoStatus::error(path, "parameter " + name + " rank", "at most 4", std::to_string(rank));
    std::vector<uint32_t> dims(rank);
    for (auto& d : dims)
      if (!r.get(d)) return IoStatus::error(path, truncated);
    const Shape& s = store.params()[i].shape();
    std::vector<uint32_t> want(s.dim.begin(), s.dim.begin() + s.rank);
    if (dims != want) return IoStatus::error(path, "parameter " + name + " shape differs", shape_str(want), shape_str(dims));
  }
  uint64_t n = 0;
  if (!r.get(n)) return IoStatus::error(path, truncated);
  if (n != static_cast<uint64_t>(store.size()))
    return IoStatus::error(path, "float count differs", std::to_string(store.size()), std::to_string(n));
  bool has_adam = flags & kHasAdam;
  if (adam && !has_adam) return IoStatus::error(path, "optimiser state missing", "Adam moments", "parameters only");
  size_t need = r.pos + sizeof(float) * n + (has_adam ? 8 + 2 * sizeof(float) * n : 0) + 8;
  if (need != buf.size()) return IoStatus::error(path, "file size differs", std::to_string(need) + " bytes", std::to_string(buf.size()) + " bytes");
  r.take(store.values(), sizeof(float) * n);
  if (adam) {
    uint64_t steps = 0;
    r.get(steps);
    adam->m().resize(n);
    adam->v().resize(n);
    r.take(adam->m().data(), sizeof(float) * n);
    r.take(adam->v().data(), sizeof(float) * n);
    adam->set_steps(static_cast<int64_t>(steps));
  }
  return IoStatus::success();
}

}  // namespace p2m::nn

// p2m_bvh_roundtrip_tool IN OUT EXPECTED_JSON: writes IN (a BVH file, the first animation of a
// glTF/GLB file, or "synthetic:gltf-like" for a channel-less skeleton with childless leaves)
// through our BVH writer to OUT, and the
// bone count, frame range and world head positions we compute to EXPECTED_JSON, for
// check_bvh_import.py to compare with what Blender's importer makes of OUT.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/bvh_reader.h"
#include "engine/bvh_writer.h"
#include "engine/gltf_reader.h"
#include "engine/kinematics.h"

using namespace p2m::engine;

namespace {

// A glTF-like clip: no channels, no End Sites, two childless leaves, a sliding shoulder,
// a root that walks. Units are metres, like glTF.
p2m::Result<Clip> synthetic_gltf_like() {
  SkeletonDesc d;
  d.names = {"root", "spine", "head", "arm_l", "hand_l", "arm_r", "hand_r"};
  d.parents = {-1, 0, 1, 1, 3, 1, 5};
  d.rest_offsets = {{0, 1, 0}, {0, 0.5, 0}, {0, 0.3, 0.05}, {0.2, 0.4, 0}, {0.3, 0, 0}, {-0.2, 0.4, 0}, {-0.3, 0, 0}};
  auto sk = Skeleton::build(d, "synthetic");
  if (!sk) return sk.status();
  MotionDesc m;
  m.frame_count = 24;
  m.joint_count = static_cast<int>(d.names.size());
  m.frame_time_s = 1.0 / 24;
  for (int f = 0; f < m.frame_count; ++f)
    for (int j = 0; j < m.joint_count; ++j) {
      Vec3 t = d.rest_offsets[j];
      if (j == 0) t = t + Vec3{0.05 * f, 0.02 * std::sin(0.5 * f), 0.01 * f};
      if (j == 3) t.x += 0.01 * std::sin(0.3 * f);
      const Vec3 axis = normalize(Vec3{std::sin(0.7 * j + 0.1 * f), 1.0, std::cos(0.3 * j)});
      m.local_rotations.push_back(axis_angle(axis, 0.4 * std::sin(0.2 * f + j)));
      m.local_translations.push_back(t);
    }
  auto mo = Motion::build(m, *sk, "synthetic");
  if (!mo) return mo.status();
  return Clip{"synthetic", "gltf-like", std::move(*sk), std::move(*mo)};
}

// The first animation of a glTF/GLB file (its rest pose when it has none).
p2m::Result<Clip> first_gltf_animation(const std::string& path) {
  auto asset = read_gltf_file(path);
  if (!asset) return asset.status();
  if (asset->animations.empty()) return Clip{path, "rest", asset->skeleton, asset->rest_pose};
  return std::move(asset->animations.front());
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: p2m_bvh_roundtrip_tool IN.bvh|IN.glb|synthetic:gltf-like OUT.bvh EXPECTED.json\n");
    return 2;
  }
  const std::string in = argv[1], out = argv[2], json = argv[3];
  auto clip = in == "synthetic:gltf-like"                       ? synthetic_gltf_like()
              : ends_with(in, ".glb") || ends_with(in, ".gltf") ? first_gltf_animation(in)
                                                                : read_bvh_file(in);
  if (!clip) {
    std::fprintf(stderr, "p2m_bvh_roundtrip_tool: %s\n", clip.message().c_str());
    return 1;
  }
  const p2m::Status written = write_bvh_file(out, clip->skeleton, clip->motion);
  if (!written) {
    std::fprintf(stderr, "p2m_bvh_roundtrip_tool: %s\n", written.message().c_str());
    return 1;
  }
  const Skeleton& sk = clip->skeleton;
  const Motion& mo = clip->motion;
  const int frames = mo.frame_count();
  int bones = 0;
  for (int j = 0; j < sk.joint_count(); ++j) bones += !sk.is_end_site(j);
  // Extent of frame 0 (bounding-box diagonal) scales the tolerance: Blender works in float32.
  const WorldPose p0 = world_pose(sk, mo, 0);
  Vec3 lo = p0.positions[0], hi = lo;
  for (const Vec3& v : p0.positions)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  const double extent = length(hi - lo);

  std::FILE* f = std::fopen(json.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "p2m_bvh_roundtrip_tool: %s: cannot write\n", json.c_str());
    return 1;
  }
  std::fprintf(f, "{\"bone_count\": %d, \"frame_count\": %d, \"extent\": %.17g, \"tolerance\": %.17g,\n \"frames\": [",
               bones, frames, extent, 1e-4 * extent);
  const int picks[3] = {0, frames / 2, frames - 1};
  for (int k = 0; k < 3; ++k) {
    const WorldPose p = world_pose(sk, mo, picks[k]);
    std::fprintf(f, "%s\n  {\"frame\": %d, \"heads\": {", k ? "," : "", picks[k]);
    bool first = true;
    for (int j = 0; j < sk.joint_count(); ++j) {
      if (sk.is_end_site(j)) continue;
      std::fprintf(f, "%s\n   %s: [%.17g, %.17g, %.17g]", first ? "" : ",", json_string(sk.name(j)).c_str(),
                   p.positions[j].x, p.positions[j].y, p.positions[j].z);
      first = false;
    }
    std::fprintf(f, "}}");
  }
  std::fprintf(f, "\n]}\n");
  if (std::fclose(f) != 0) return 1;
  return 0;
}
